# Header-only pieces both tools use (exact number text, Boost.Program_options messages).
add_library(common INTERFACE)
target_include_directories(common INTERFACE ${CMAKE_SOURCE_DIR})
