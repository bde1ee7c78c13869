# The physics is the shared spring-damper model (engine/physics), which the emulator behind
# ladder-robotd steps too.
ladder_add_plugin(spring_damper KIND world SOURCES spring_damper_world.cc LINK ladder_physics)

if(LADDER_BUILD_TESTS)
  # The physics is tested directly; the plugin through its built library, against ideal_spring.
  add_executable(spring_damper_test test/spring_damper_test.cc)
  target_link_libraries(spring_damper_test PRIVATE ladder_testing ladder_physics)
  target_compile_definitions(spring_damper_test PRIVATE
    LADDER_PLUGIN_DIR="${LADDER_PLUGIN_OUTPUT_DIR}")
  add_dependencies(spring_damper_test ladder_plugin_spring_damper ladder_plugin_ideal_spring
                   ladder_plugin_alg2)
  gtest_discover_tests(spring_damper_test)
endif()
