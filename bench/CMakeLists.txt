# Benchmarks, run on demand (never by CTest).
add_executable(bench_paper bench_paper.cpp)
target_link_libraries(bench_paper PRIVATE simcore)
if(OpenMP_CXX_FOUND)
  target_link_libraries(bench_paper PRIVATE OpenMP::OpenMP_CXX)
endif()
set_target_properties(bench_paper PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
