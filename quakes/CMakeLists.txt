# plfit (Clauset-Shalizi-Newman power-law fits) from Debian's libplfit-dev, via pkg-config.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PLFIT QUIET IMPORTED_TARGET libplfit)
endif()
require_pkg(PLFIT_FOUND "libplfit (power-law fitting)" "libplfit-dev")

add_library(quakes_core STATIC
  analysis/series.cpp
  analysis/increments.cpp
  analysis/detect.cpp
  analysis/regime.cpp
  analysis/steady.cpp
  analysis/spectrum.cpp
  analysis/stats.cpp
  analysis/diagram.cpp
  io/run.cpp
  io/json.cpp
  io/output.cpp
  io/catalog_export.cpp
  io/event_export.cpp
  app/options.cpp
  app/analysis.cpp
  app/report.cpp
  app/commands.cpp
  app/increments_command.cpp
  app/detect_command.cpp
  app/catalog_command.cpp
  app/regime_command.cpp
  app/spectrum_command.cpp
  app/stats_command.cpp
  app/summary_command.cpp
  app/export_command.cpp
  app/diagram_command.cpp
  app/point.cpp)
target_include_directories(quakes_core PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(quakes_core SYSTEM PRIVATE ${FFTW3_INCLUDE})
# nlohmann-json is public: quakes/io/json.h hands its type to the commands.
target_link_libraries(quakes_core PUBLIC common formats PkgConfig::PLFIT ${FFTW3_LIB} Boost::program_options
  nlohmann_json::nlohmann_json)
target_include_directories(quakes_core PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(quakes_core code_version)

add_executable(quakes app/main.cpp)
target_link_libraries(quakes PRIVATE quakes_core)
set_target_properties(quakes PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
