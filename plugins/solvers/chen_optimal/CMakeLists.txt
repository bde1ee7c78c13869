ladder_add_plugin(chen_optimal KIND solver
                  SOURCES chen_optimal_solver.cc chen_math.cc
                  LINK GSL::gsl)
target_include_directories(ladder_plugin_chen_optimal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

if(LADDER_BUILD_TESTS)
  # The math is tested directly; the plugin is tested through its built library.
  add_executable(chen_optimal_test test/chen_math_test.cc test/chen_optimal_test.cc chen_math.cc)
  target_include_directories(chen_optimal_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(chen_optimal_test PRIVATE ladder_testing GSL::gsl)
  target_compile_definitions(chen_optimal_test PRIVATE
    LADDER_PLUGIN_FILE="$<TARGET_FILE:ladder_plugin_chen_optimal>")
  add_dependencies(chen_optimal_test ladder_plugin_chen_optimal)
  gtest_discover_tests(chen_optimal_test)
endif()
