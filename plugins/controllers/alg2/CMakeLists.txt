ladder_add_plugin(alg2 KIND controller SOURCES alg2_controller.cc)
# ALG2 is defined as an extension of ALG1 and reuses its law header.
target_include_directories(ladder_plugin_alg2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../alg1)

if(LADDER_BUILD_TESTS)
  add_executable(alg2_test test/alg2_test.cc)
  target_link_libraries(alg2_test PRIVATE ladder_testing)
  # The n-robot law is also tested by itself, at two robots against the pair's.
  target_include_directories(alg2_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                             ${CMAKE_CURRENT_SOURCE_DIR}/../alg1)
  target_compile_definitions(alg2_test PRIVATE
    LADDER_PLUGIN_FILE="$<TARGET_FILE:ladder_plugin_alg2>"
    LADDER_ALG1_FILE="$<TARGET_FILE:ladder_plugin_alg1>")
  add_dependencies(alg2_test ladder_plugin_alg2 ladder_plugin_alg1)
  gtest_discover_tests(alg2_test)
endif()
