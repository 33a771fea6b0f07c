# Both command-line tools fed a catalogue of bad inputs, as processes. The records and the
# checkpoint they read are made once, by the fixture below (a tiny run, about 7 s).
set(BAD_INPUTS_RECORDS "${CMAKE_CURRENT_BINARY_DIR}/bad_inputs_records")
add_executable(test_bad_inputs test_bad_inputs.cpp)
target_link_libraries(test_bad_inputs PRIVATE GTest::gtest_main)
target_compile_definitions(test_bad_inputs PRIVATE SHEARSIM_BIN="$<TARGET_FILE:shearsim>"
  QUAKES_BIN="$<TARGET_FILE:quakes>" SOURCE_DIR="${CMAKE_SOURCE_DIR}" RECORDS_DIR="${BAD_INPUTS_RECORDS}")
add_dependencies(test_bad_inputs shearsim quakes)
# the runs of tests/cli/make_records.sh (which the test also runs itself when run by hand)
add_test(NAME bad_inputs_records COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_records.sh $<TARGET_FILE:shearsim>
         ${CMAKE_SOURCE_DIR}/simulator/scenes/tiny.ini ${BAD_INPUTS_RECORDS})
# long (as the catalogue that reads it): its strain-0.5 run outlasts the timeout under ASan + UBSan
set_tests_properties(bad_inputs_records PROPERTIES FIXTURES_SETUP bad_inputs TIMEOUT 300 LABELS long)
gtest_discover_tests(test_bad_inputs DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED bad_inputs LABELS long)
