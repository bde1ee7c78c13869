ladder_add_plugin(alg3 KIND controller SOURCES alg3_controller.cc)

if(LADDER_BUILD_TESTS)
  add_executable(alg3_test test/alg3_test.cc)
  target_link_libraries(alg3_test PRIVATE ladder_testing)
  target_compile_definitions(alg3_test PRIVATE
    LADDER_PLUGIN_FILE="$<TARGET_FILE:ladder_plugin_alg3>"
    LADDER_ALG2_FILE="$<TARGET_FILE:ladder_plugin_alg2>"
    LADDER_WORLD_FILE="$<TARGET_FILE:ladder_plugin_ideal_spring>")
  add_dependencies(alg3_test ladder_plugin_alg3 ladder_plugin_alg2 ladder_plugin_ideal_spring)
  gtest_discover_tests(alg3_test)
endif()
