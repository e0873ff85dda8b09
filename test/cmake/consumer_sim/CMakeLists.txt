# An outside project that links the simulator from an installed Furrow:
# find_package(furrow COMPONENTS sim) -> furrow::sim, furrow::io and
# furrow::sil (software in the loop).
cmake_minimum_required(VERSION 3.22)
project(furrow_sim_consumer LANGUAGES CXX)
find_package(furrow 0.1 REQUIRED COMPONENTS sim)
add_executable(sim_consumer main.cc)
target_compile_features(sim_consumer PRIVATE cxx_std_20)
target_link_libraries(sim_consumer PRIVATE furrow::sim furrow::io furrow::sil)
