cmake_minimum_required(VERSION 3.25)
project(ladder VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Experiment engine for two omnidirectional robots carrying a ladder")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LADDER_BUILD_TESTS "Build the unit, end-to-end and fixture targets" ON)
option(LADDER_BUILD_BENCHMARKS "Build the Google Benchmark targets in tests/bench" ON)
option(LADDER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LADDER_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)
option(LADDER_PYTHON "Build the Python module ladder (python/, docs/python.md) when pybind11 is found" ON)
set(LADDER_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where cmake --install puts the Python package ladder (relative to the prefix, or absolute)")
option(LADDER_WERROR "Turn compiler warnings into errors (scripts/test sets it; a newer compiler may warn more)" OFF)

# Layout contract: executables in <build>/bin, plugins in <build>/lib/ladder/plugins.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(LADDER_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/ladder/plugins)

if(LADDER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LADDER_SANITIZE_THREAD)
  if(LADDER_SANITIZE)
    message(FATAL_ERROR "LADDER_SANITIZE_THREAD and LADDER_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
if(LADDER_WERROR)
  add_compile_options(-Werror)
endif()
# No code here reads errno after a math call; without this flag every std::sqrt in the step loop
# carries a branch to the libm wrapper that sets errno.
add_compile_options(-fno-math-errno)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports a false -Wrestrict inside std::string concatenation (GCC bug 105329).
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict>)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(LadderDependencies)
include(LadderPlugin)

if(LADDER_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

add_subdirectory(engine)
add_subdirectory(plugins)
add_subdirectory(reports)
add_subdirectory(hw_drivers)
# The Python module: optional, on when pybind11 (Debian's pybind11-dev) is found. Not under the
# sanitizers: an instrumented extension cannot be loaded by the uninstrumented python3 without
# preloading the sanitizer's runtime into the interpreter, whose own allocations (CPython keeps
# memory to the end by design) it would then report; the engine the module calls is tested there.
if(LADDER_PYTHON AND (LADDER_SANITIZE OR LADDER_SANITIZE_THREAD))
  message(STATUS "ladder: the Python module (python/) and its python.* tests are not built under "
                 "the sanitizers (LADDER_SANITIZE, LADDER_SANITIZE_THREAD)")
elseif(LADDER_PYTHON)
  # Debian's interpreter, for which pybind11-dev, python3-numpy and python3-pandas are installed,
  # unless -DPython3_EXECUTABLE names another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    message(STATUS "ladder: the Python module, for ${Python3_EXECUTABLE} (${Python3_VERSION}), "
                   "pybind11 ${pybind11_VERSION}")
    add_subdirectory(python)
  else()
    message(STATUS "ladder: the Python module is not built: pybind11 or Python's headers are "
                   "missing (scripts/deps installs pybind11-dev and python3-dev)")
  endif()
endif()
if(LADDER_BUILD_TESTS OR LADDER_BUILD_BENCHMARKS)
  add_subdirectory(tests)
endif()

# Under AddressSanitizer + UBSan the product is instrumented: the engine, the CLI, the plugins,
# the drivers and the reports, which is what the tests run and call. The test executables' own
# code (gtest assertions, fixtures of the test, the end-to-end drivers of the CLI) is compiled
# without the instrumentation, which halves the preset's build time (docs/quality.md);
# LADDER_SANITIZE_TEST_CODE=ON instruments it too.
option(LADDER_SANITIZE_TEST_CODE "Under LADDER_SANITIZE, instrument the test executables' own code" OFF)
if(LADDER_SANITIZE AND NOT LADDER_SANITIZE_TEST_CODE)
  function(ladder_leave_test_code_uninstrumented dir)
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(target IN LISTS targets)
      get_target_property(type ${target} TYPE)
      if(type STREQUAL "EXECUTABLE" AND target MATCHES "_test$")
        get_target_property(options ${target} COMPILE_OPTIONS)
        list(REMOVE_ITEM options -fsanitize=address,undefined -fno-sanitize-recover=all)
        set_target_properties(${target} PROPERTIES COMPILE_OPTIONS "${options}")
        # Tests that must know the programs they run are instrumented (AddressSanitizer's
        # quarantine holds freed memory back) cannot ask the compiler any more.
        target_compile_definitions(${target} PRIVATE LADDER_ASAN_BUILD=1)
      endif()
    endforeach()
    get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
    foreach(subdir IN LISTS subdirs)
      ladder_leave_test_code_uninstrumented(${subdir})
    endforeach()
  endfunction()
  ladder_leave_test_code_uninstrumented(${PROJECT_SOURCE_DIR})
endif()

# Install layout (docs/plugin-guide.md, section 1): <prefix>/bin, <prefix>/lib/ladder/plugins
# (each plugin installs itself, see cmake/LadderPlugin.cmake), <prefix>/include/ladder,
# <prefix>/lib/cmake/Ladder, and the report specs and shipped configs under <prefix>/share/ladder.
set(CMAKE_INSTALL_INCLUDEDIR include)
install(TARGETS ladder ladder-robotd RUNTIME DESTINATION bin)
install(TARGETS ladder_sdk EXPORT LadderTargets)
install(DIRECTORY engine/include/ladder DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY reports/specs/ DESTINATION share/ladder/reports FILES_MATCHING PATTERN "*.toml")
install(DIRECTORY configs/ DESTINATION share/ladder/configs)
install(EXPORT LadderTargets NAMESPACE Ladder:: DESTINATION lib/cmake/Ladder)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/LadderConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/LadderConfig.cmake
  INSTALL_DESTINATION lib/cmake/Ladder
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
# The package's version is the plugin ABI's: a project asking for Ladder 1 gets any ABI 1.x.
file(STRINGS engine/include/ladder/plugin_abi.h _abi_lines REGEX "#define LADDER_ABI_M(AJOR|INOR)")
string(REGEX MATCH "MAJOR ([0-9]+)u" _ignored "${_abi_lines}")
set(LADDER_ABI_MAJOR ${CMAKE_MATCH_1})
string(REGEX MATCH "MINOR ([0-9]+)u" _ignored "${_abi_lines}")
set(LADDER_ABI_MINOR ${CMAKE_MATCH_1})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/LadderConfigVersion.cmake
  VERSION ${LADDER_ABI_MAJOR}.${LADDER_ABI_MINOR} COMPATIBILITY SameMajorVersion
  ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/cmake/LadderConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/LadderConfigVersion.cmake
              cmake/LadderPlugin.cmake
        DESTINATION lib/cmake/Ladder)
