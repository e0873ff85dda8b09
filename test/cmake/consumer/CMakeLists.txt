# An outside project that links the embedded controller library only.
cmake_minimum_required(VERSION 3.22)
project(furrow_consumer LANGUAGES CXX)
find_package(furrow 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE furrow::control)
