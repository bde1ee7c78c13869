# Reports: plotting and trajectory rendering on OpenCV, the paper's report spec, the HTML report,
# and the evaluation of the paper's claims from a results DB. Used by the `ladder` CLI; the
# engine core does not depend on it.
add_library(ladder_reports STATIC
  src/canvas.cc
  src/claims.cc
  src/plot.cc
  src/report.cc
  src/trajectory_render.cc
  src/viewer.cc)
target_include_directories(ladder_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ladder_reports
  PUBLIC ladder_engine OpenCV::core OpenCV::imgproc
  PRIVATE OpenCV::imgcodecs OpenCV::videoio SQLite::SQLite3 tomlplusplus::tomlplusplus)
target_compile_definitions(ladder_reports PRIVATE
  LADDER_REPORT_SPEC_DIR="${CMAKE_CURRENT_SOURCE_DIR}/specs")

# The reports module: the C entry point (module/reports_module.h) that `ladder report` and
# `ladder render` load on demand, as <build>/lib/ladder/ladder-reports.so (installed as
# <prefix>/lib/ladder/ladder-reports.so). The static libraries inside it keep their symbols to
# themselves (--exclude-libs), so the module's copy of the engine never binds to another.
add_library(ladder_reports_module_api INTERFACE)
target_include_directories(ladder_reports_module_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/module)
add_library(ladder_reports_module MODULE module/reports_module.cc)
target_link_libraries(ladder_reports_module PRIVATE ladder_reports ladder_reports_module_api)
target_link_options(ladder_reports_module PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(ladder_reports_module PROPERTIES
  PREFIX "" OUTPUT_NAME ladder-reports
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/ladder
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
install(TARGETS ladder_reports_module LIBRARY DESTINATION lib/ladder)

if(LADDER_BUILD_TESTS)
  add_executable(reports_test
    test/canvas_test.cc
    test/claims_test.cc
    test/plot_test.cc
    test/report_test.cc
    test/svg_test.cc
    test/trajectory_render_test.cc
    test/viewer_test.cc)
  target_link_libraries(reports_test PRIVATE ladder_reports ladder_testing OpenCV::imgcodecs
                        SQLite::SQLite3)
  gtest_discover_tests(reports_test)
endif()
