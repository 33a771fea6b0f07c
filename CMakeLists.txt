cmake_minimum_required(VERSION 3.20)
project(granular_quakes VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Floating point. -O3 without -ffast-math: every operation stays IEEE-754 (correctly rounded,
# in program order), so runs are bit-reproducible and restart-equivalent. -ffp-contract=off: no
# fused multiply-adds either, so a build for a CPU with FMA gives the same bits as the portable
# one. -fno-math-errno (sqrt never sets errno) and -fno-trapping-math (no code looks at
# floating-point exception flags, so both arms of a select may be evaluated) let GCC vectorise
# the branch-free force kernel; neither changes a computed value.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-math-errno -fno-trapping-math)
# -Wno-psabi: the sphere pass keeps its sums in 32-byte vectors (simulator/kernel/lanes.h) in
# always-inlined helpers; GCC's note that such vectors would pass differently between functions
# of a portable build does not apply to code that no call boundary separates.
add_compile_options(-Wno-psabi)
# Instruction set: portable x86-64 by default; SHEARSIM_ARCH=native (this CPU), x86-64-v3
# (AVX2) or x86-64-v4 (AVX-512) lets GCC use wider vectors (no fused operations either way).
set(SHEARSIM_ARCH "" CACHE STRING "-march value for the build (empty: the compiler's default)")
if(SHEARSIM_ARCH)
  add_compile_options(-march=${SHEARSIM_ARCH})
endif()
# Sanitizer build (ASan + UBSan) for the test suite (README "Sanitizer build and fuzzing"): -O1
# for speed with readable stack traces, without -DNDEBUG so that Eigen's own assertions check
# too; any UB report stops the process, so that the test fails on it.
option(SHEARSIM_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer at -O1" OFF)
if(SHEARSIM_SANITIZE)
  set(CMAKE_CXX_FLAGS_RELEASE "-O1")
  set(CMAKE_C_FLAGS_RELEASE "-O1")
  set(SHEARSIM_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined)
  add_compile_options(${SHEARSIM_SANITIZE_FLAGS})
  add_link_options(${SHEARSIM_SANITIZE_FLAGS})
endif()
# libFuzzer targets (fuzz/README.md), clang only. Everything compiled in such a build carries
# the fuzzer's coverage instrumentation and ASan + UBSan, so that the libraries the targets
# call are explored and checked too; only the fuzz_* targets are meant to be built there.
option(SHEARSIM_FUZZ "build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(SHEARSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SHEARSIM_FUZZ needs clang (cmake -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  set(CMAKE_CXX_FLAGS_RELEASE "-O1 -g")
  set(CMAKE_C_FLAGS_RELEASE "-O1 -g")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
find_package(Threads REQUIRED)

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
find_package(OpenSSL QUIET COMPONENTS Crypto)
require_pkg(OPENSSL_FOUND "OpenSSL libcrypto (SHA-256)" "libssl-dev")
find_package(nlohmann_json 3 QUIET)
require_pkg(nlohmann_json_FOUND "nlohmann-json (JSON outputs)" "nlohmann-json3-dev")
find_package(GTest QUIET)
require_pkg(GTest_FOUND "GoogleTest" "libgtest-dev")

# Code version stored in every record, checkpoint and catalog: generated at build time
# (code_version.h), so it names the commit actually built.
add_custom_target(code_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/code_version.h
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/code_version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/code_version.h
  COMMENT "code version")

add_subdirectory(common)
add_subdirectory(formats)
add_subdirectory(simulator)
if(EXISTS ${CMAKE_SOURCE_DIR}/quakes/CMakeLists.txt)
  add_subdirectory(quakes)
endif()
add_subdirectory(bench)
if(SHEARSIM_FUZZ)
  add_subdirectory(fuzz)
endif()

enable_testing()
add_subdirectory(tests)
