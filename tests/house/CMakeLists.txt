# The shape of the code (each command is the test): no include cycle between directories.
add_test(NAME House.NoIncludeCycleBetweenDirectories
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/include_graph.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(House.NoIncludeCycleBetweenDirectories PROPERTIES SKIP_RETURN_CODE 77)
# No source file over 500 lines, no function over 80 (needs Universal Ctags; skipped without).
add_test(NAME House.NoFileOver500LinesNoFunctionOver80
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sizes.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(House.NoFileOver500LinesNoFunctionOver80 PROPERTIES SKIP_RETURN_CODE 77)
# The pair pass of every law is vector code (GCC's vectoriser report; skipped without GCC).
add_test(NAME House.PairPassOfEveryLawVectorises
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pair_pass_vectorises.sh ${CMAKE_SOURCE_DIR} ${CMAKE_CXX_COMPILER}
                 ${EIGEN3_INCLUDE_DIR})
set_tests_properties(House.PairPassOfEveryLawVectorises PROPERTIES SKIP_RETURN_CODE 77)
