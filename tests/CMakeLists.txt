include(GoogleTest)
add_subdirectory(simulator)
add_subdirectory(formats)
add_subdirectory(quakes)
