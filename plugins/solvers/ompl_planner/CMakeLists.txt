# The planning on OMPL, apart from the plugin's glue so that it is tested alone.
add_library(ladder_ompl_plan STATIC carry_planner.cc)
set_target_properties(ladder_ompl_plan PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ladder_ompl_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(ladder_ompl_plan SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(ladder_ompl_plan PUBLIC ladder_sdk PRIVATE ${OMPL_LIBRARIES})

ladder_add_plugin(ompl_planner KIND solver
                  SOURCES ompl_planner_solver.cc
                  LINK ladder_ompl_plan)

if(LADDER_BUILD_TESTS)
  add_executable(ompl_plan_test test/carry_planner_test.cc)
  target_link_libraries(ompl_plan_test PRIVATE ladder_ompl_plan GTest::gtest GTest::gtest_main)
  gtest_discover_tests(ompl_plan_test)
endif()
