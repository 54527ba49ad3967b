# A consumer of the installed header-only core alone. run.cmake configures it with every other package
# disabled and no system search path: find_package(orbmaint COMPONENTS core) needs only a C++ compiler.
cmake_minimum_required(VERSION 3.20)
project(orbmaint_core_consumer LANGUAGES CXX)
find_package(orbmaint 0.1 REQUIRED COMPONENTS core)
if(TARGET orbmaint::io)
  message(FATAL_ERROR "find_package(orbmaint COMPONENTS core) defined orbmaint::io")
endif()

# Every installed core header, compiled from the installed tree with the core target alone.
get_target_property(include_dir orbmaint::core INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB_RECURSE headers RELATIVE ${include_dir} ${include_dir}/orbmaint/*.hpp)
list(FILTER headers EXCLUDE REGEX "^orbmaint/(io|geo)/")  # the io and geo components
list(TRANSFORM headers REPLACE "(.+)" "#include \"\\1\"")
list(JOIN headers "\n" includes)
file(CONFIGURE OUTPUT all_headers.cpp CONTENT "${includes}\n")

add_executable(consumer main.cpp ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp)
target_link_libraries(consumer PRIVATE orbmaint::core)
