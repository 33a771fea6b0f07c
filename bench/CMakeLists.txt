# Benchmarks, run on demand (never by CTest).
add_executable(bench_paper bench_paper.cpp bench_scene.cpp bench_lammps.cpp bench_identity.cpp bench_report.cpp)
target_link_libraries(bench_paper PRIVATE simcore)
set_target_properties(bench_paper PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# What the bench prints about its own build, so that a pasted output is self-describing.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bench_build_type)
get_directory_property(_bench_options COMPILE_OPTIONS)
list(JOIN _bench_options " " _bench_options)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bench_build_type}} ${_bench_options}" _bench_flags)
target_compile_definitions(bench_paper PRIVATE
  BENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  BENCH_CXX_FLAGS="${_bench_flags}")
