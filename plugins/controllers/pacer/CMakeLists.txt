ladder_add_plugin(pacer KIND controller SOURCES pacer_controller.cc)

if(LADDER_BUILD_TESTS)
  add_executable(pacer_test test/pacer_test.cc)
  target_link_libraries(pacer_test PRIVATE ladder_testing)
  target_compile_definitions(pacer_test PRIVATE
    LADDER_PLUGIN_FILE="$<TARGET_FILE:ladder_plugin_pacer>"
    LADDER_WORLD_FILE="$<TARGET_FILE:ladder_plugin_ideal_spring>")
  add_dependencies(pacer_test ladder_plugin_pacer ladder_plugin_ideal_spring)
  gtest_discover_tests(pacer_test)
endif()
