ladder_add_plugin(hardware KIND world SOURCES hardware_world.cc LINK ladder_robot_link)

if(LADDER_BUILD_TESTS)
  # Through its built library against ladder-robotd started by the test, on loopback ports.
  add_executable(hardware_world_test test/hardware_world_test.cc)
  target_link_libraries(hardware_world_test PRIVATE ladder_testing ladder_robot_link)
  target_include_directories(hardware_world_test PRIVATE ${PROJECT_SOURCE_DIR}/hw_drivers/test)
  target_compile_definitions(hardware_world_test PRIVATE
    LADDER_PLUGIN_DIR="${LADDER_PLUGIN_OUTPUT_DIR}"
    LADDER_ROBOTD="$<TARGET_FILE:ladder-robotd>")
  add_dependencies(hardware_world_test ladder_plugin_hardware ladder_plugin_alg2
                   ladder_plugin_spring_damper ladder-robotd)
  gtest_discover_tests(hardware_world_test PROPERTIES TIMEOUT 120)
endif()
