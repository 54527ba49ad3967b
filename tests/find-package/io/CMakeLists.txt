# A consumer of the installed package with its compiled edges: find_package(orbmaint) loads both
# components and finds their dependencies itself.
cmake_minimum_required(VERSION 3.20)
project(orbmaint_io_consumer LANGUAGES C CXX)
find_package(orbmaint 0.1 REQUIRED)

# Every installed io header, compiled from the installed tree with the package's targets alone.
get_target_property(include_dir orbmaint::core INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB_RECURSE headers RELATIVE ${include_dir} ${include_dir}/orbmaint/io/*.hpp)
list(TRANSFORM headers REPLACE "(.+)" "#include \"\\1\"")
list(JOIN headers "\n" includes)
file(CONFIGURE OUTPUT all_headers.cpp CONTENT "${includes}\n")

add_executable(consumer main.cpp ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp)
target_link_libraries(consumer PRIVATE orbmaint::core orbmaint::io)
