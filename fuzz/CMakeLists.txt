# libFuzzer targets (fuzz/README.md). Included from the top level with -DSHEARSIM_FUZZ=ON and
# clang, which also instruments the libraries built here. The start-file and INI targets
# compile their sources directly (as tests/simulator does for START_FILE_SOURCES, set in
# simulator/) so that a fuzz build does not wait for the simulator.
set(FUZZ_LINK -fsanitize=fuzzer,address,undefined)

add_executable(fuzz_ini fuzz_ini.cpp ${CMAKE_SOURCE_DIR}/simulator/config/config.cpp
  ${CMAKE_SOURCE_DIR}/simulator/config/option_table.cpp
  ${CMAKE_SOURCE_DIR}/simulator/config/ini.cpp)
target_include_directories(fuzz_ini PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(fuzz_ini PRIVATE Boost::program_options Eigen3::Eigen)

foreach(t fuzz_lammps_data fuzz_extxyz)
  add_executable(${t} ${t}.cpp ${START_FILE_SOURCES})
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR})
endforeach()

# The record reader as quakes uses it: structured edits of a valid record (fuzz_record), and
# raw file bytes (fuzz_record_raw), which mostly reach libhdf5's own parsing.
set(RECORD_SOURCES ${CMAKE_SOURCE_DIR}/quakes/io/run.cpp ${CMAKE_SOURCE_DIR}/quakes/analysis/series.cpp)
add_executable(fuzz_record fuzz_record.cpp ${RECORD_SOURCES})
add_executable(fuzz_record_raw fuzz_record.cpp ${RECORD_SOURCES})
target_compile_definitions(fuzz_record_raw PRIVATE FUZZ_RECORD_RAW)
foreach(t fuzz_record fuzz_record_raw)
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${t} PRIVATE formats)
endforeach()

foreach(t fuzz_ini fuzz_lammps_data fuzz_extxyz fuzz_record fuzz_record_raw)
  target_link_options(${t} PRIVATE ${FUZZ_LINK})
  set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
