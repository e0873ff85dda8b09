# An outside project (a robot's own build) that links the deployable
# controller node: furrow::deploy, which is furrow::control plus LCM.
cmake_minimum_required(VERSION 3.22)
project(furrow_deploy_consumer LANGUAGES CXX)
find_package(furrow 0.1 REQUIRED COMPONENTS deploy)
add_executable(deploy_consumer main.cc)
target_link_libraries(deploy_consumer PRIVATE furrow::deploy)
