# The planner apart from the plugin's glue, so that its tests link it with a geometry of their own.
add_library(ladder_guided_planner STATIC guided_planner.cc)
set_target_properties(ladder_guided_planner PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ladder_guided_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ladder_guided_planner PUBLIC ladder_sdk)

ladder_add_plugin(guided KIND controller SOURCES guided_controller.cc LINK ladder_guided_planner)

if(LADDER_BUILD_TESTS)
  # The planner and the controller class against a hand-written corridor geometry.
  add_executable(guided_planner_test test/guided_planner_test.cc)
  target_link_libraries(guided_planner_test PRIVATE ladder_guided_planner GTest::gtest
                        GTest::gtest_main)
  gtest_discover_tests(guided_planner_test)

  # Whole runs through the real CLI: they skip while the host fills no pose query.
  add_executable(guided_cli_test test/guided_cli_test.cc)
  target_link_libraries(guided_cli_test PRIVATE ladder_testing nlohmann_json::nlohmann_json)
  target_compile_definitions(guided_cli_test PRIVATE
    LADDER_CLI="$<TARGET_FILE:ladder>"
    LADDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(guided_cli_test ladder ladder_plugin_guided ladder_plugin_goal_seeker
                   ladder_plugin_ideal_spring)
  gtest_discover_tests(guided_cli_test PROPERTIES TIMEOUT 600)
endif()
