# Start-file readers and writers; built from the source directly so that the test does not
# wait for the rest of the simulator library.
add_executable(test_start_file test_start_file.cpp ${CMAKE_SOURCE_DIR}/simulator/start_file.cpp)
target_include_directories(test_start_file PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(test_start_file PRIVATE GTest::gtest_main GTest::gmock)
gtest_discover_tests(test_start_file)
