# Both command-line tools fed a catalogue of bad inputs, as processes.
add_executable(test_bad_inputs test_bad_inputs.cpp)
target_link_libraries(test_bad_inputs PRIVATE GTest::gtest_main)
target_compile_definitions(test_bad_inputs PRIVATE SHEARSIM_BIN="$<TARGET_FILE:shearsim>"
  QUAKES_BIN="$<TARGET_FILE:quakes>" SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_bad_inputs shearsim quakes)
gtest_discover_tests(test_bad_inputs DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
