# Every dependency is a Debian package installed by scripts/deps; nothing is downloaded at build time.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(GSL 2.5 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(TBB REQUIRED)
# Ipopt (Debian's coinor-libipopt-dev) has no CMake package; its pkg-config file names it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
if(LADDER_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(LADDER_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# OpenCV, only the four modules the reports use (Debian's libopencv-{core,imgproc,imgcodecs,
# videoio}-dev). Those packages ship headers and libraries but no CMake package (that comes with
# libopencv-dev and its ninety other packages), so the targets OpenCV::<module> are made here.
find_path(LADDER_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
if(NOT LADDER_OPENCV_INCLUDE_DIR)
  message(FATAL_ERROR "OpenCV headers not found: run scripts/deps "
                      "(apt-get install libopencv-core-dev libopencv-imgproc-dev "
                      "libopencv-imgcodecs-dev libopencv-videoio-dev)")
endif()
foreach(module core imgproc imgcodecs videoio)
  find_library(LADDER_OPENCV_${module}_LIBRARY opencv_${module})
  if(NOT LADDER_OPENCV_${module}_LIBRARY)
    message(FATAL_ERROR "OpenCV's ${module} library not found: run scripts/deps "
                        "(apt-get install libopencv-${module}-dev)")
  endif()
  add_library(OpenCV::${module} UNKNOWN IMPORTED)
  set_target_properties(OpenCV::${module} PROPERTIES
    IMPORTED_LOCATION ${LADDER_OPENCV_${module}_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${LADDER_OPENCV_INCLUDE_DIR})
endforeach()

# OMPL (Debian's libompl-dev), for the ompl_planner solver. Its pkg-config file carries -std=c++14
# and a bad -L entry, so its CMake package is used; it links only with Boost's serialization,
# filesystem and system libraries installed beside it (scripts/deps installs them).
find_package(ompl REQUIRED PATHS /usr/share/ompl/cmake)
if(NOT OMPL_INCLUDE_DIRS OR NOT OMPL_LIBRARIES)
  message(FATAL_ERROR "OMPL's CMake package gave no include directories or libraries: run "
                      "scripts/deps (apt-get install libompl-dev libboost-serialization-dev "
                      "libboost-filesystem-dev libboost-system-dev)")
endif()
