# The transcription and its Ipopt solve, apart from the plugin's glue so that it is tested alone.
add_library(ladder_collocation_math STATIC collocation_math.cc)
set_target_properties(ladder_collocation_math PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ladder_collocation_math PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ladder_collocation_math PUBLIC ladder_sdk PkgConfig::IPOPT)

if(LADDER_BUILD_TESTS)
  add_executable(collocation_test test/collocation_math_test.cc)
  target_link_libraries(collocation_test PRIVATE ladder_collocation_math GTest::gtest
                        GTest::gtest_main)
  gtest_discover_tests(collocation_test)
endif()
