# The shape of the code: no include cycle between directories (the command is the test).
add_test(NAME House.NoIncludeCycleBetweenDirectories
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/include_graph.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(House.NoIncludeCycleBetweenDirectories PROPERTIES SKIP_RETURN_CODE 77)
