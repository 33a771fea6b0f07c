include(GoogleTest)
add_subdirectory(simulator)
