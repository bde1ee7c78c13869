ladder_add_plugin(ideal_spring KIND world SOURCES ideal_spring_world.cc)

if(LADDER_BUILD_TESTS)
  add_executable(ideal_spring_test test/ideal_spring_test.cc)
  target_link_libraries(ideal_spring_test PRIVATE ladder_testing)
  target_compile_definitions(ideal_spring_test PRIVATE
    LADDER_PLUGIN_FILE="$<TARGET_FILE:ladder_plugin_ideal_spring>")
  add_dependencies(ideal_spring_test ladder_plugin_ideal_spring)
  gtest_discover_tests(ideal_spring_test)
endif()
