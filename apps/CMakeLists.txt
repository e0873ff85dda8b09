add_executable(furrow furrow/main.cc furrow/study_command.cc furrow/plot_command.cc
  furrow/spy_command.cc furrow/integer_option.cc)
target_link_libraries(furrow PRIVATE furrow::io furrow::lcm furrow::sil
  CLI11::CLI11)
target_compile_definitions(furrow PRIVATE
  FURROW_VERSION="${PROJECT_VERSION}"
  FURROW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
furrow_set_warnings(furrow)
install(TARGETS furrow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The deployable controller as a process: the scenario's MissionController
# (furrow::control) on LCM (furrow::deploy), configured by the control
# side's reader (furrow::config: yaml-cpp, no simulator).
add_executable(furrow-controller furrow_controller/main.cc)
target_link_libraries(furrow-controller PRIVATE furrow::deploy furrow::config
  CLI11::CLI11)
target_compile_definitions(furrow-controller PRIVATE
  FURROW_VERSION="${PROJECT_VERSION}")
furrow_set_warnings(furrow-controller)
install(TARGETS furrow-controller RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
