# The SDK: headers a plugin author includes (C ABI + header-only C++ adapter). Header-only.
add_library(ladder_sdk INTERFACE)
add_library(Ladder::sdk ALIAS ladder_sdk)
set_target_properties(ladder_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(ladder_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(ladder_sdk INTERFACE Eigen3::Eigen)
target_compile_features(ladder_sdk INTERFACE cxx_std_17)

find_package(Git QUIET)
set(LADDER_GIT_DESCRIBE "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE LADDER_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
endif()
configure_file(src/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.h @ONLY)
# The commit and its dirty flag, read at every build (an experiment stores them): a configure-time
# value would go stale with each commit made after configuring.
add_custom_target(ladder_git_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/src/git_version.h.in
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/git_version.h
          -DGIT_EXECUTABLE=${GIT_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/cmake/GitVersion.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/git_version.h
  COMMENT "Reading the source tree's git commit"
  VERBATIM)

# CRC-32, shared by the engine (result files) and the robot link (frames), which a world plugin
# links without the rest of the engine: its own folder, so that linking it exposes no header of
# the engine's.
add_library(ladder_crc32 STATIC crc32/crc32.cc)
target_include_directories(ladder_crc32 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/crc32)

# Physics models shared by a world plugin and the robot emulator (the spring-damper model), so
# that both step the same equations and neither includes the other's headers (docs/design.md).
add_library(ladder_physics INTERFACE)
target_include_directories(ladder_physics INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/physics)
target_link_libraries(ladder_physics INTERFACE ladder_sdk GSL::gsl)

# The engine core. It knows no concrete plugin: it must build and pass its tests with none present.
add_library(ladder_engine STATIC
  src/config.cc
  src/experiment.cc
  src/instance.cc
  src/interrupt.cc
  src/plugin_registry.cc
  src/record_filter.cc
  src/reference.cc
  src/results_merge.cc
  src/results_query.cc
  src/results_store.cc
  src/pose_query.cc
  src/scene_model.cc
  src/scene_geometry.cc
  src/scene_templates.cc
  src/sha256.cc
  src/summary_json.cc
  src/simulation.cc
  src/sweep.cc
  src/sweep_runner.cc
  src/text.cc)
target_include_directories(ladder_engine PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src
  ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(ladder_engine ladder_git_version)
target_link_libraries(ladder_engine
  PUBLIC ladder_sdk ladder_crc32 nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus SQLite::SQLite3 TBB::tbb ${CMAKE_DL_LIBS})

add_executable(ladder cli/main.cc cli/commands.cc cli/keys_command.cc cli/new_plugin.cc
                      cli/reports_loader.cc cli/shell_docs.cc)
# No OpenCV here: `report` and `render` load the reports module (reports/module) when they run,
# so every other command starts without its libraries (docs/design.md). Building ladder builds
# the module too.
target_link_libraries(ladder PRIVATE ladder_engine ladder_reports_module_api CLI11::CLI11
                      ${CMAKE_DL_LIBS})
add_dependencies(ladder ladder_reports_module)
# The man page, made by ladder itself from its command line (so it cannot drift from it), and
# installed with it.
set(LADDER_MAN_PAGE ${PROJECT_BINARY_DIR}/share/man/man1/ladder.1)
add_custom_command(OUTPUT ${LADDER_MAN_PAGE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/man/man1
  COMMAND $<TARGET_FILE:ladder> manpage -o ${LADDER_MAN_PAGE}
  DEPENDS ladder
  COMMENT "Writing the man page ladder(1)"
  VERBATIM)
add_custom_target(ladder_man_page ALL DEPENDS ${LADDER_MAN_PAGE})
install(FILES ${LADDER_MAN_PAGE} DESTINATION share/man/man1)

# Test support shared by the engine's, the plugins' and the end-to-end tests.
if(LADDER_BUILD_TESTS)
  add_library(ladder_testing INTERFACE)
  target_include_directories(ladder_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/testing)
  target_link_libraries(ladder_testing INTERFACE ladder_engine GTest::gtest GTest::gtest_main)
  add_subdirectory(test)
endif()

