cmake_minimum_required(VERSION 3.20)
project(granular_quakes VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O3 without -ffast-math: the force loop must stay IEEE-exact so that runs are
# bit-reproducible and restart-equivalent.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra)

# A missing dependency stops configuration naming the Debian package that provides it.
macro(require_pkg found name debpkg)
  if(NOT ${found})
    message(FATAL_ERROR "${name} not found: install the Debian package '${debpkg}' (apt-get install ${debpkg})")
  endif()
endmacro()

find_package(Eigen3 3.3 QUIET NO_MODULE)
require_pkg(Eigen3_FOUND "Eigen3" "libeigen3-dev")
find_package(HDF5 QUIET COMPONENTS C)
require_pkg(HDF5_FOUND "HDF5 (C library)" "libhdf5-dev")
find_package(Boost 1.70 QUIET COMPONENTS program_options)
require_pkg(Boost_FOUND "Boost.Program_options" "libboost-program-options-dev")
find_library(FFTW3_LIB fftw3)
find_path(FFTW3_INCLUDE fftw3.h)
if(FFTW3_LIB AND FFTW3_INCLUDE)
  set(FFTW3_FOUND TRUE)
endif()
require_pkg(FFTW3_FOUND "FFTW3" "libfftw3-dev")
find_package(GTest QUIET)
require_pkg(GTest_FOUND "GoogleTest" "libgtest-dev")
find_package(OpenMP QUIET COMPONENTS CXX)

# Code version stored in every record, checkpoint and catalog: generated at build time
# (code_version.h), so it names the commit actually built.
add_custom_target(code_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/code_version.h
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/code_version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/code_version.h
  COMMENT "code version")

add_subdirectory(formats)
add_subdirectory(simulator)
if(EXISTS ${CMAKE_SOURCE_DIR}/quakes/CMakeLists.txt)
  add_subdirectory(quakes)
endif()
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
