add_executable(test_formats test_formats.cpp test_checkpoint.cpp test_async_writer.cpp)
target_link_libraries(test_formats PRIVATE formats GTest::gtest_main)
# The schema document is checked against the table in schema.h.
target_compile_definitions(test_formats PRIVATE
  FORMATS_SCHEMA_MD="${CMAKE_CURRENT_SOURCE_DIR}/../../formats/SCHEMA.md")
gtest_discover_tests(test_formats)
