add_executable(furrow furrow/main.cc furrow/study_command.cc)
target_link_libraries(furrow PRIVATE furrow::io furrow::lcm CLI11::CLI11)
target_compile_definitions(furrow PRIVATE
  FURROW_VERSION="${PROJECT_VERSION}"
  FURROW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
furrow_set_warnings(furrow)
install(TARGETS furrow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
