ladder_add_plugin(alg1 KIND controller SOURCES alg1_controller.cc)
target_include_directories(ladder_plugin_alg1 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

if(LADDER_BUILD_TESTS)
  add_executable(alg1_test test/alg1_test.cc)
  target_link_libraries(alg1_test PRIVATE ladder_testing)
target_include_directories(alg1_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(alg1_test PRIVATE
    LADDER_PLUGIN_FILE="$<TARGET_FILE:ladder_plugin_alg1>")
  add_dependencies(alg1_test ladder_plugin_alg1)
  gtest_discover_tests(alg1_test)
endif()
