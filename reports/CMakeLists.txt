# Reports: plotting and trajectory rendering on OpenCV, the paper's report spec, the HTML report,
# and the evaluation of the paper's claims from a results DB. Used by the `ladder` CLI; the
# engine core does not depend on it.
add_library(ladder_reports STATIC
  src/canvas.cc
  src/claims.cc
  src/plot.cc
  src/report.cc
  src/trajectory_render.cc)
target_include_directories(ladder_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ladder_reports
  PUBLIC ladder_engine OpenCV::core OpenCV::imgproc
  PRIVATE OpenCV::imgcodecs OpenCV::videoio SQLite::SQLite3 tomlplusplus::tomlplusplus)
target_compile_definitions(ladder_reports PRIVATE
  LADDER_REPORT_SPEC_DIR="${CMAKE_CURRENT_SOURCE_DIR}/specs")

if(LADDER_BUILD_TESTS)
  add_executable(reports_test
    test/canvas_test.cc
    test/claims_test.cc
    test/plot_test.cc
    test/report_test.cc
    test/trajectory_render_test.cc)
  target_link_libraries(reports_test PRIVATE ladder_reports ladder_testing OpenCV::imgcodecs
                        SQLite::SQLite3)
  gtest_discover_tests(reports_test)
endif()
