# End-to-end tests: the real `ladder` executable on the shipped configs and on bad input, and
# properties of whole runs with the real plugins.
add_executable(cli_test cli_test.cc layering_test.cc)
target_link_libraries(cli_test PRIVATE ladder_testing nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE
  LADDER_CLI="$<TARGET_FILE:ladder>"
  LADDER_REPORTS_MODULE_FILE="$<TARGET_FILE:ladder_reports_module>"
  LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LADDER_FIXTURE_ROOT="${LADDER_FIXTURE_ROOT}")
add_dependencies(cli_test ladder ladder_plugin_alg1 ladder_plugin_alg2 ladder_plugin_ideal_spring
                 ladder_plugin_chen_optimal
                 ladder_test_fixtures)
gtest_discover_tests(cli_test)

add_executable(simulation_properties_test simulation_properties_test.cc)
target_link_libraries(simulation_properties_test PRIVATE ladder_testing)
target_compile_definitions(simulation_properties_test PRIVATE
  LADDER_PLUGIN_DIR="${LADDER_PLUGIN_OUTPUT_DIR}")
add_dependencies(simulation_properties_test ladder_plugin_alg1 ladder_plugin_alg2 ladder_plugin_alg3
                 ladder_plugin_ideal_spring)
gtest_discover_tests(simulation_properties_test)

add_executable(hot_loop_allocation_test hot_loop_allocation_test.cc)
target_link_libraries(hot_loop_allocation_test PRIVATE ladder_testing)
target_compile_definitions(hot_loop_allocation_test PRIVATE
  LADDER_PLUGIN_DIR="${LADDER_PLUGIN_OUTPUT_DIR}")
add_dependencies(hot_loop_allocation_test ladder_plugin_alg1 ladder_plugin_alg2
                 ladder_plugin_ideal_spring)
# AddressSanitizer replaces operator new itself; the count is only meaningful without it.
if(NOT LADDER_SANITIZE)
  gtest_discover_tests(hot_loop_allocation_test)
endif()

# GCC 12 false positives in code these tests only use: std::regex under the sanitizers, and
# the counting operator new/delete pair (malloc/free behind replaceable operators).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(cli_test PRIVATE -Wno-maybe-uninitialized)
  target_compile_options(hot_loop_allocation_test PRIVATE -Wno-mismatched-new-delete)
endif()

add_executable(sweep_db_test sweep_db_test.cc)
target_link_libraries(sweep_db_test PRIVATE ladder_testing nlohmann_json::nlohmann_json
                      SQLite::SQLite3)
target_compile_definitions(sweep_db_test PRIVATE
  LADDER_CLI="$<TARGET_FILE:ladder>"
  LADDER_FIXTURE_ROOT="${LADDER_FIXTURE_ROOT}")
add_dependencies(sweep_db_test ladder ladder_plugin_alg1 ladder_plugin_alg2
                 ladder_plugin_ideal_spring ladder_plugin_chen_optimal ladder_test_fixtures)
gtest_discover_tests(sweep_db_test)

# A damaged DB refused by every command, --resume of another plugin build, devices as DBs, and
# `ladder query` streaming (bounded memory, --max-rows, :experiment, JSON of non-UTF-8 text).
add_executable(results_db_trust_test results_db_trust_test.cc)
target_link_libraries(results_db_trust_test PRIVATE ladder_testing nlohmann_json::nlohmann_json
                      SQLite::SQLite3)
target_compile_definitions(results_db_trust_test PRIVATE
  LADDER_CLI="$<TARGET_FILE:ladder>"
  LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(results_db_trust_test ladder ladder_plugin_alg1 ladder_plugin_alg2
                 ladder_plugin_ideal_spring ladder_plugin_chen_optimal)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(results_db_trust_test PRIVATE -Wno-maybe-uninitialized)  # std::regex
endif()
gtest_discover_tests(results_db_trust_test PROPERTIES TIMEOUT 300)

add_executable(sweep_resume_test sweep_resume_test.cc)
target_link_libraries(sweep_resume_test PRIVATE ladder_testing nlohmann_json::nlohmann_json
                      SQLite::SQLite3)
target_compile_definitions(sweep_resume_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(sweep_resume_test ladder ladder_plugin_alg1 ladder_plugin_alg2
                 ladder_plugin_ideal_spring ladder_plugin_chen_optimal)
gtest_discover_tests(sweep_resume_test PROPERTIES TIMEOUT 600)

# Finished work survives slow points, signals, plugins that never return or call exit().
add_executable(sweep_durability_test sweep_durability_test.cc)
target_link_libraries(sweep_durability_test PRIVATE ladder_testing SQLite::SQLite3)
target_compile_definitions(sweep_durability_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_FIXTURE_ROOT="${LADDER_FIXTURE_ROOT}")
if(LADDER_SANITIZE OR LADDER_SANITIZE_THREAD)
  # Process start, plugin loading and exit take several times longer: wider time bounds.
  target_compile_definitions(sweep_durability_test PRIVATE LADDER_SANITIZED_BUILD=1)
endif()
add_dependencies(sweep_durability_test ladder ladder_plugin_alg1 ladder_plugin_ideal_spring
                 ladder_test_fixtures)
gtest_discover_tests(sweep_durability_test PROPERTIES TIMEOUT 300)

add_executable(report_cli_test report_cli_test.cc)
target_link_libraries(report_cli_test PRIVATE ladder_testing OpenCV::core OpenCV::imgcodecs
                      OpenCV::videoio SQLite::SQLite3)
target_compile_definitions(report_cli_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(report_cli_test ladder ladder_plugin_alg1 ladder_plugin_alg2
                 ladder_plugin_ideal_spring ladder_plugin_chen_optimal ladder_plugin_goal_seeker)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(report_cli_test PRIVATE -Wno-maybe-uninitialized)  # std::regex, GCC 12
endif()
gtest_discover_tests(report_cli_test PROPERTIES TIMEOUT 300)

add_executable(spring_damper_report_test spring_damper_report_test.cc)
target_link_libraries(spring_damper_report_test PRIVATE ladder_testing OpenCV::core
                      OpenCV::imgcodecs)
target_compile_definitions(spring_damper_report_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(spring_damper_report_test ladder ladder_plugin_alg1 ladder_plugin_alg2
                 ladder_plugin_spring_damper ladder_plugin_chen_optimal)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(spring_damper_report_test PRIVATE -Wno-maybe-uninitialized)  # std::regex
endif()
gtest_discover_tests(spring_damper_report_test PROPERTIES TIMEOUT 300)

add_executable(hardware_cli_test hardware_cli_test.cc)
target_link_libraries(hardware_cli_test PRIVATE ladder_testing ladder_robot_link SQLite::SQLite3)
target_include_directories(hardware_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/hw_drivers/test)
target_compile_definitions(hardware_cli_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_ROBOTD="$<TARGET_FILE:ladder-robotd>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(hardware_cli_test ladder ladder-robotd ladder_plugin_hardware ladder_plugin_alg2
                 ladder_plugin_spring_damper ladder_plugin_chen_optimal)
gtest_discover_tests(hardware_cli_test PROPERTIES TIMEOUT 300)

# Installs this build into a scratch prefix and builds scaffolded plugins out of tree against it.
add_executable(plugin_sdk_test plugin_sdk_test.cc)
target_link_libraries(plugin_sdk_test PRIVATE ladder_testing nlohmann_json::nlohmann_json
                      SQLite::SQLite3)
target_compile_definitions(plugin_sdk_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LADDER_BUILD_DIR="${PROJECT_BINARY_DIR}"
                           LADDER_FIXTURE_ROOT="${LADDER_FIXTURE_ROOT}")
add_dependencies(plugin_sdk_test ladder ladder_man_page ladder-robotd ladder_test_fixtures ladder_plugin_alg1
                 ladder_plugin_alg2 ladder_plugin_ideal_spring ladder_plugin_spring_damper
                 ladder_plugin_hardware ladder_plugin_chen_optimal ladder_plugin_alg3)
gtest_discover_tests(plugin_sdk_test PROPERTIES TIMEOUT 600)

# The bad-input corpus (tests/bad_inputs/README.md): one test per case file. The binary reads the
# case files when it runs; it is relinked when one is added or changed, so that the list of tests
# ctest knows is rediscovered.
file(GLOB LADDER_BAD_INPUT_CASES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/tests/bad_inputs/cases/*.toml)
add_executable(bad_inputs_test bad_inputs_test.cc)
set_target_properties(bad_inputs_test PROPERTIES LINK_DEPENDS "${LADDER_BAD_INPUT_CASES}")
target_link_libraries(bad_inputs_test PRIVATE ladder_testing tomlplusplus::tomlplusplus
                      SQLite::SQLite3)
target_compile_definitions(bad_inputs_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_ROBOTD="$<TARGET_FILE:ladder-robotd>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LADDER_FIXTURE_ROOT="${LADDER_FIXTURE_ROOT}")
add_dependencies(bad_inputs_test ladder ladder-robotd ladder_test_fixtures ladder_plugin_alg1
                 ladder_plugin_alg2 ladder_plugin_alg3 ladder_plugin_ideal_spring
                 ladder_plugin_spring_damper ladder_plugin_hardware ladder_plugin_chen_optimal)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(bad_inputs_test PRIVATE -Wno-maybe-uninitialized)  # std::regex, GCC 12
endif()
gtest_discover_tests(bad_inputs_test PROPERTIES TIMEOUT 120)

# The paper's rows bit for bit (configs/paper.toml, about 2 s).
add_executable(paper_digest_test paper_digest_test.cc)
target_link_libraries(paper_digest_test PRIVATE ladder_testing SQLite::SQLite3)
target_compile_definitions(paper_digest_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(paper_digest_test ladder ladder_plugin_alg1 ladder_plugin_alg2
                 ladder_plugin_ideal_spring ladder_plugin_chen_optimal)
gtest_discover_tests(paper_digest_test PROPERTIES TIMEOUT 300)

# One geometry type (docs/design.md): the sources use ladder::Vec2, with the C ABI's vector, the
# wire's numbers and OpenCV's points each at its one boundary.
add_executable(geometry_types_test geometry_types_test.cc)
target_link_libraries(geometry_types_test PRIVATE GTest::gtest GTest::gtest_main)
target_compile_definitions(geometry_types_test PRIVATE LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(geometry_types_test)

# `ladder keys`: every listed engine key at its default is accepted by `ladder run`, a value
# outside a listed range is refused quoting that range, and docs/user-guide.md's tables are the
# list.
add_executable(keys_cli_test keys_cli_test.cc)
target_link_libraries(keys_cli_test PRIVATE ladder_testing nlohmann_json::nlohmann_json)
target_compile_definitions(keys_cli_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(keys_cli_test ladder ladder_plugin_alg2 ladder_plugin_ideal_spring
                 ladder_plugin_goal_seeker)
gtest_discover_tests(keys_cli_test)

# Plugins as users built them against the ABI 1.3 SDK (tests/e2e/fixtures/abi_1_3/README.md): the
# frozen 1.3 headers and Eigen are their whole include path (not ladder_add_plugin, whose
# Ladder::sdk would put today's engine/include on it), and they land in a folder of their own.
set(LADDER_ABI_1_3_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/abi_1_3)
set(LADDER_ABI_1_3_OUTPUT_DIR ${PROJECT_BINARY_DIR}/test-fixtures/abi_1_3)
set(LADDER_ABI_1_3_TARGETS "")
# ladder_abi_1_3_fixture(<name> <folder> <source>): <LADDER_ABI_1_3_OUTPUT_DIR>/<name>.so from
# fixtures/abi_1_3/<folder>/<source>.
function(ladder_abi_1_3_fixture name folder source)
  set(target ladder_abi_1_3_${name})
  add_library(${target} MODULE ${LADDER_ABI_1_3_SOURCE_DIR}/${folder}/${source})
  target_include_directories(${target} PRIVATE ${LADDER_ABI_1_3_SOURCE_DIR}
                             ${LADDER_ABI_1_3_SOURCE_DIR}/${folder})
  target_link_libraries(${target} PRIVATE Eigen3::Eigen)
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${LADDER_ABI_1_3_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  set(LADDER_ABI_1_3_TARGETS ${LADDER_ABI_1_3_TARGETS} ${target} PARENT_SCOPE)
endfunction()
ladder_abi_1_3_fixture(alg1_v13 alg1_v13 alg1_controller.cc)
ladder_abi_1_3_fixture(ideal_spring_v13 ideal_spring_v13 ideal_spring_world.cc)
ladder_abi_1_3_fixture(scaffold_v13 scaffold_v13 scaffold_v13.cc)

# Those plugins load in today's ladder, give today's alg1 and ideal_spring results bit for bit, and
# are refused with the reason in the scenes they cannot handle.
add_executable(abi_compat_test abi_compat_test.cc)
target_link_libraries(abi_compat_test PRIVATE ladder_testing nlohmann_json::nlohmann_json
                      SQLite::SQLite3)
target_compile_definitions(abi_compat_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_ABI_1_3_DIR="${LADDER_ABI_1_3_OUTPUT_DIR}"
                           LADDER_ABI_1_3_SOURCE_DIR="${LADDER_ABI_1_3_SOURCE_DIR}"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LADDER_COMPILE_COMMANDS="${PROJECT_BINARY_DIR}/compile_commands.json")
add_dependencies(abi_compat_test ladder ${LADDER_ABI_1_3_TARGETS} ladder_plugin_alg1
                 ladder_plugin_ideal_spring ladder_plugin_goal_seeker ladder_plugin_chen_optimal)
gtest_discover_tests(abi_compat_test PROPERTIES TIMEOUT 300)

# Runs of scenes with the real plugins (docs/scenes.md): rigidity, rigid motions, relabelling, and
# collisions against an exact check of the test's own.
add_executable(scene_properties_test scene_properties_test.cc)
target_link_libraries(scene_properties_test PRIVATE ladder_testing)
target_compile_definitions(scene_properties_test PRIVATE
  LADDER_PLUGIN_DIR="${LADDER_PLUGIN_OUTPUT_DIR}")
add_dependencies(scene_properties_test ladder_plugin_alg1 ladder_plugin_alg2
                 ladder_plugin_ideal_spring ladder_plugin_goal_seeker)
gtest_discover_tests(scene_properties_test)

# Scenes through the CLI and the results DB of schema 3: the example scenes, the rows of scenes,
# and a DB of schema 2 read, migrated after a copy, and merged.
add_executable(scene_db_test scene_db_test.cc)
target_link_libraries(scene_db_test PRIVATE ladder_testing nlohmann_json::nlohmann_json
                      SQLite::SQLite3)
target_compile_definitions(scene_db_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(scene_db_test ladder ladder_reports_module ladder_plugin_alg2
                 ladder_plugin_ideal_spring ladder_plugin_chen_optimal ladder_plugin_goal_seeker)
gtest_discover_tests(scene_db_test PROPERTIES TIMEOUT 300)

# Robots of different speeds through the CLI (docs/capabilities.md): a sweep of B's speed with the
# collocation reference in two threads, equal speeds bit for bit the paper's rows, ladder solve.
add_executable(capabilities_cli_test capabilities_cli_test.cc)
target_link_libraries(capabilities_cli_test PRIVATE ladder_testing nlohmann_json::nlohmann_json
                      SQLite::SQLite3)
target_compile_definitions(capabilities_cli_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(capabilities_cli_test ladder ladder_reports_module ladder_plugin_goal_seeker ladder_plugin_alg1 ladder_plugin_alg2
                 ladder_plugin_alg3 ladder_plugin_pacer ladder_plugin_ideal_spring
                 ladder_plugin_collocation)
gtest_discover_tests(capabilities_cli_test PROPERTIES TIMEOUT 300)

# Shell completion (bash, zsh, fish, each in the real shell where installed) and the man page,
# both made from the command line's own definition; the user guide's synopsis.
add_executable(shell_docs_test shell_docs_test.cc)
target_link_libraries(shell_docs_test PRIVATE ladder_testing)
target_compile_definitions(shell_docs_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LADDER_BUILD_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(shell_docs_test ladder ladder_man_page)
gtest_discover_tests(shell_docs_test PROPERTIES TIMEOUT 120)

# configs/slurm/paper-array.sbatch on a real one-node Slurm cluster that the test starts on this
# machine (munged, slurmctld and slurmd configured in a scratch folder): its shards merged equal
# the single-process run, a failed task fails. Named slurm.*; skipped without root or without the
# packages (scripts/deps installs them).
add_executable(slurm_cluster_test slurm_cluster_test.cc)
target_link_libraries(slurm_cluster_test PRIVATE ladder_testing SQLite::SQLite3)
target_compile_definitions(slurm_cluster_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(slurm_cluster_test ladder ladder_plugin_alg1 ladder_plugin_alg2 ladder_plugin_alg3
                 ladder_plugin_ideal_spring ladder_plugin_chen_optimal)
gtest_discover_tests(slurm_cluster_test TEST_PREFIX "slurm." PROPERTIES TIMEOUT 300 LABELS slurm)

# The ompl_planner reference through the CLI (docs/obstacles.md): ladder solve CONFIG round a
# corner below and above the bound, the motion's freedom and speeds, seeds at any thread count;
# the obstacles experiment and its report on a smaller sweep.
add_executable(obstacles_cli_test obstacles_cli_test.cc)
target_link_libraries(obstacles_cli_test PRIVATE ladder_testing nlohmann_json::nlohmann_json
                      SQLite::SQLite3)
target_compile_definitions(obstacles_cli_test PRIVATE LADDER_CLI="$<TARGET_FILE:ladder>"
                           LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(obstacles_cli_test ladder ladder_plugin_goal_seeker ladder_plugin_ideal_spring
                 ladder_plugin_ompl_planner ladder_plugin_collocation ladder_plugin_alg1
                 ladder_plugin_alg2 ladder_plugin_alg3 ladder_plugin_guided)
gtest_discover_tests(obstacles_cli_test PROPERTIES TIMEOUT 300)

# The ladder-round-a-corner theorem against ompl_planner on a small grid of widths and lengths
# (docs/obstacles.md, "The theory check"); the full grid is scripts/corner-theory --grid full.
add_test(NAME theory.corner
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/corner-theory --grid small
                 --ladder $<TARGET_FILE:ladder>)
set_tests_properties(theory.corner PROPERTIES TIMEOUT 900)
