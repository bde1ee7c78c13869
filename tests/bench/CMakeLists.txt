# Google Benchmark targets. Run: build/release/bin/step_loop_bench (see docs/performance.md).
add_executable(step_loop_bench step_loop_bench.cc)
target_link_libraries(step_loop_bench PRIVATE ladder_engine benchmark::benchmark)
target_compile_definitions(step_loop_bench PRIVATE LADDER_PLUGIN_DIR="${LADDER_PLUGIN_OUTPUT_DIR}")
add_dependencies(step_loop_bench ladder_plugin_alg1 ladder_plugin_alg2 ladder_plugin_ideal_spring)
if(LADDER_BUILD_TESTS)
  # Smoke run only: checks the benchmark works; timings are never asserted in tests.
  add_test(NAME step_loop_bench_smoke
           COMMAND step_loop_bench --benchmark_min_time=0.01 --benchmark_filter=Paper)
endif()

# The collision check of one state of a scene (docs/performance.md).
add_executable(scene_collision_bench scene_collision_bench.cc)
target_link_libraries(scene_collision_bench PRIVATE ladder_engine benchmark::benchmark)
if(LADDER_BUILD_TESTS)
  add_test(NAME scene_collision_bench_smoke
           COMMAND scene_collision_bench --benchmark_min_time=0.01)
endif()

add_executable(slow_down_bench slow_down_bench.cc)
target_link_libraries(slow_down_bench PRIVATE ladder_sdk benchmark::benchmark)
target_include_directories(slow_down_bench PRIVATE ${PROJECT_SOURCE_DIR}/plugins/controllers/alg1)

add_executable(solver_bench solver_bench.cc)
target_link_libraries(solver_bench PRIVATE ladder_engine benchmark::benchmark)
target_compile_definitions(solver_bench PRIVATE LADDER_PLUGIN_DIR="${LADDER_PLUGIN_OUTPUT_DIR}")
add_dependencies(solver_bench ladder_plugin_chen_optimal)
if(LADDER_BUILD_TESTS)
  add_test(NAME solver_bench_smoke COMMAND solver_bench --benchmark_min_time=0.01)
endif()

add_executable(sweep_bench sweep_bench.cc)
target_link_libraries(sweep_bench PRIVATE ladder_engine benchmark::benchmark)
target_compile_definitions(sweep_bench PRIVATE LADDER_PLUGIN_DIR="${LADDER_PLUGIN_OUTPUT_DIR}"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(sweep_bench ladder_plugin_alg1 ladder_plugin_alg2 ladder_plugin_ideal_spring
                 ladder_plugin_chen_optimal)
if(LADDER_BUILD_TESTS)
  add_test(NAME sweep_bench_smoke
           COMMAND sweep_bench --benchmark_filter=InsertRuns --benchmark_min_time=0.01)
endif()

add_executable(robot_link_bench robot_link_bench.cc)
target_link_libraries(robot_link_bench PRIVATE ladder_robot_emulator ladder_physics ladder_engine
                      benchmark::benchmark)
if(LADDER_BUILD_TESTS)
  add_test(NAME robot_link_bench_smoke
           COMMAND robot_link_bench --benchmark_filter=SpringDamper --benchmark_min_time=0.01)
endif()

# Start-up of the real executables (fork, exec, wait): ladder --version and a quick run, beside
# ladder-robotd --help (docs/performance.md).
add_executable(startup_bench startup_bench.cc)
target_link_libraries(startup_bench PRIVATE benchmark::benchmark)
target_compile_definitions(startup_bench PRIVATE LADDER_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(startup_bench ladder ladder-robotd ladder_plugin_alg2 ladder_plugin_ideal_spring)
if(LADDER_BUILD_TESTS)
  add_test(NAME startup_bench_smoke
           COMMAND startup_bench --benchmark_min_time=0.01 --benchmark_filter=Version)
endif()

# The collocation solver's transcription on Ipopt, per solve of paper-family instances and of
# random ones (target: under 50 ms per paper-family solve).
add_executable(collocation_bench collocation_bench.cc)
target_link_libraries(collocation_bench PRIVATE ladder_collocation_math benchmark::benchmark)
if(LADDER_BUILD_TESTS)
  add_test(NAME collocation_bench_smoke
           COMMAND collocation_bench --benchmark_min_time=0.01 --benchmark_filter=Paper)
endif()
