ladder_add_plugin(spring_damper KIND world SOURCES spring_damper_world.cc LINK GSL::gsl)
target_include_directories(ladder_plugin_spring_damper PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

if(LADDER_BUILD_TESTS)
  # The physics is tested directly; the plugin through its built library, against ideal_spring.
  add_executable(spring_damper_test test/spring_damper_test.cc)
  target_include_directories(spring_damper_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(spring_damper_test PRIVATE ladder_testing GSL::gsl)
  target_compile_definitions(spring_damper_test PRIVATE
    LADDER_PLUGIN_DIR="${LADDER_PLUGIN_OUTPUT_DIR}")
  add_dependencies(spring_damper_test ladder_plugin_spring_damper ladder_plugin_ideal_spring
                   ladder_plugin_alg2)
  gtest_discover_tests(spring_damper_test)
endif()
