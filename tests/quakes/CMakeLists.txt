# quakes: analyses on synthetic series (no record needed), the catalog file, the CLI end to
# end on synthetic records and on the committed demo record (diagram), and a real record of
# the tiny scene made by a CTest fixture.
set(QUAKES_SCHEMA_MD "${CMAKE_SOURCE_DIR}/formats/SCHEMA.md")
set(TINY_FOR_QUAKES "${CMAKE_CURRENT_BINARY_DIR}/tiny_for_quakes.h5")

add_executable(test_quakes
  test_increments.cpp test_detect.cpp test_regime.cpp test_spectrum.cpp test_stats.cpp
  test_catalog.cpp test_cli.cpp test_export.cpp test_steady.cpp test_steady_drift.cpp
  test_steady_params.cpp test_diagram.cpp)
target_include_directories(test_quakes PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_quakes PRIVATE quakes_core GTest::gtest_main)
target_compile_definitions(test_quakes PRIVATE FORMATS_SCHEMA_MD="${QUAKES_SCHEMA_MD}"
  QUAKES_BIN="$<TARGET_FILE:quakes>" DEMO_RECORD="${CMAKE_SOURCE_DIR}/data-samples/demo/demo_series.h5")
add_dependencies(test_quakes quakes)
gtest_discover_tests(test_quakes DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The tiny scene sheared to strain 0.5 (a few increment intervals past its default 0.05;
# about 6 s on one core) is the real record of the tests below.
add_test(NAME quakes_tiny_record
  COMMAND $<TARGET_FILE:shearsim> --config ${CMAKE_SOURCE_DIR}/simulator/scenes/tiny.ini
          --output.file=${TINY_FOR_QUAKES} --protocol.strain_target=0.5)
# long (as the tests that read it): a sanitizer build takes longer than the timeout for it.
set_tests_properties(quakes_tiny_record PROPERTIES FIXTURES_SETUP quakes_tiny TIMEOUT 300 LABELS long)

add_executable(test_quakes_real test_real.cpp test_export_real.cpp)
target_include_directories(test_quakes_real PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_quakes_real PRIVATE quakes_core GTest::gtest_main)
target_compile_definitions(test_quakes_real PRIVATE QUAKES_BIN="$<TARGET_FILE:quakes>"
  TINY_RECORD="${TINY_FOR_QUAKES}")
add_dependencies(test_quakes_real quakes shearsim)
gtest_discover_tests(test_quakes_real DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED quakes_tiny TIMEOUT 300 LABELS long)
