# The robot link: the wire protocol, the driver library (linked by the hardware world plugin, so it
# needs nothing of the engine but CRC-32, and the SDK's header for Vec2, the type of its messages'
# points) and ladder-robotd, the emulator of the two robots behind it. docs/hardware.md describes
# the protocol.
add_library(ladder_robot_link STATIC src/robot_link.cc src/robot_driver.cc src/tcp.cc)
target_include_directories(ladder_robot_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ladder_robot_link PUBLIC ladder_sdk PRIVATE ladder_crc32)

# The emulator steps the spring-damper model the spring_damper world steps (engine/physics).
add_library(ladder_robot_emulator STATIC src/emulator.cc)
target_link_libraries(ladder_robot_emulator PUBLIC ladder_robot_link ladder_sdk
                      PRIVATE ladder_physics)

add_executable(ladder-robotd robotd/main.cc)
target_link_libraries(ladder-robotd PRIVATE ladder_robot_emulator CLI11::CLI11)

if(LADDER_BUILD_TESTS)
  add_executable(robot_link_test test/robot_link_test.cc test/robot_driver_test.cc
                 test/emulator_test.cc)
  target_link_libraries(robot_link_test PRIVATE ladder_robot_emulator ladder_physics
                        ladder_testing)
  target_include_directories(robot_link_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_compile_definitions(robot_link_test PRIVATE LADDER_ROBOTD="$<TARGET_FILE:ladder-robotd>")
  add_dependencies(robot_link_test ladder-robotd)
  gtest_discover_tests(robot_link_test)
endif()
