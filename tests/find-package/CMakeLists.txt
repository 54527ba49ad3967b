# A minimal consumer of an installed orbmaint: proves find_package(orbmaint) and the targets work.
cmake_minimum_required(VERSION 3.20)
project(orbmaint_consumer LANGUAGES C CXX)
find_package(orbmaint 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE orbmaint::core orbmaint::io)
