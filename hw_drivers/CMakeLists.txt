# The robot link (wire protocol and, later, the driver library and ladder-robotd, the emulator of
# the two robots behind it). docs/hardware.md describes the protocol.
add_library(ladder_robot_link STATIC src/robot_link.cc src/robot_driver.cc src/tcp.cc)
target_include_directories(ladder_robot_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ladder_robot_link PUBLIC ladder_engine)

if(LADDER_BUILD_TESTS)
  add_executable(robot_link_test test/robot_link_test.cc test/robot_driver_test.cc)
  target_link_libraries(robot_link_test PRIVATE ladder_robot_link ladder_testing)
  gtest_discover_tests(robot_link_test)
endif()
