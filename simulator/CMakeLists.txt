# The start-file readers and writers; tests/simulator and fuzz/ compile them directly too.
set(START_FILE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/start/text_fields.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/start/lammps_data.cpp ${CMAKE_CURRENT_SOURCE_DIR}/start/extxyz.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/start/extxyz_comment.cpp)
set(START_FILE_SOURCES ${START_FILE_SOURCES} PARENT_SCOPE)

# Directories, each including only those before it (tests/house/include_graph.sh checks it):
# core (particle data, text) <- contact, neighbour, parallel, integrate, start (start files)
# <- kernel (the force passes) <- engine <- config (every option) <- record <- protocol <- app.
add_library(simcore STATIC
  engine/engine.cpp
  kernel/fast_forces.cpp
  parallel/pool.cpp
  neighbour/verlet_list.cpp
  ${START_FILE_SOURCES}
  config/config.cpp
  config/option_table.cpp
  config/ini.cpp
  record/recorder.cpp
  record/quake_trigger.cpp
  record/event_windows.cpp
  protocol/scene.cpp
  protocol/protocol.cpp
  app/run.cpp
  app/outputs.cpp
  app/accuracy.cpp)
target_include_directories(simcore PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(simcore PUBLIC common formats Eigen3::Eigen Boost::program_options Threads::Threads)
target_compile_definitions(simcore PUBLIC SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(simcore PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(simcore code_version)

# Leave-out check (bench/leave_out.sh): a build with only the Coulomb law compiled in.
option(SHEARSIM_CH_ONLY "compile only the CH contact law (for the leave-out benchmark)" OFF)
if(SHEARSIM_CH_ONLY)
  target_compile_definitions(simcore PUBLIC SHEARSIM_CH_ONLY)
endif()

add_executable(shearsim app/main.cpp)
target_link_libraries(shearsim PRIVATE simcore)
set_target_properties(shearsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
