# The transcription and its Ipopt solve, apart from the plugin's glue so that it is tested alone.
add_library(ladder_collocation_math STATIC collocation_math.cc)
set_target_properties(ladder_collocation_math PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ladder_collocation_math PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ladder_collocation_math PUBLIC ladder_sdk PkgConfig::IPOPT)

ladder_add_plugin(collocation KIND solver
                  SOURCES collocation_solver.cc
                  LINK ladder_collocation_math)

if(LADDER_BUILD_TESTS)
  add_executable(collocation_test test/collocation_math_test.cc)
  target_link_libraries(collocation_test PRIVATE ladder_collocation_math GTest::gtest
                        GTest::gtest_main)
  gtest_discover_tests(collocation_test)

  # Through the built libraries and the engine's solver call: the plugin, and its agreement with
  # chen_optimal (docs/collocation.md, "Cross-validation").
  add_executable(collocation_solver_test test/collocation_solver_test.cc)
  target_link_libraries(collocation_solver_test PRIVATE ladder_testing)
  target_compile_definitions(collocation_solver_test PRIVATE
    LADDER_PLUGIN_FILE="$<TARGET_FILE:ladder_plugin_collocation>"
    LADDER_CHEN_PLUGIN_FILE="$<TARGET_FILE:ladder_plugin_chen_optimal>")
  add_dependencies(collocation_solver_test ladder_plugin_collocation ladder_plugin_chen_optimal)
  gtest_discover_tests(collocation_solver_test)
endif()
