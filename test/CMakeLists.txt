find_package(GTest REQUIRED)
include(GoogleTest)

# furrow_add_test(<name> <source> LIBS ...): one GoogleTest executable,
# registered test by test with ctest.
function(furrow_add_test name source)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FURROW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FURROW_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FURROW_CLI="$<TARGET_FILE:furrow>")
  furrow_set_warnings(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    TEST_PREFIX "${name}."
    DISCOVERY_TIMEOUT 60)
endfunction()

furrow_add_test(core_geometry_test core/geometry_test.cc LIBS furrow::core)
furrow_add_test(core_time_test core/time_test.cc LIBS furrow::core)
furrow_add_test(core_contract_test core/contract_test.cc LIBS furrow::core)
furrow_add_test(core_validity_test core/validity_test.cc LIBS furrow::core)
furrow_add_test(core_utf8_test core/utf8_test.cc LIBS furrow::core)
furrow_add_test(control_heading_error_tracker_test
  control/heading_error_tracker_test.cc LIBS furrow::control)
furrow_add_test(plant_kinematic_bicycle_test plant/kinematic_bicycle_test.cc
  LIBS furrow::sim)
furrow_add_test(sim_scheduler_test sim/scheduler_test.cc LIBS furrow::sim)
furrow_add_test(sim_integrator_test sim/integrator_test.cc
  LIBS furrow::sim)
furrow_add_test(sim_cosimulator_test sim/cosimulator_test.cc LIBS furrow::sim)
furrow_add_test(sim_scenario_runner_test sim/scenario_runner_test.cc LIBS furrow::io)
furrow_add_test(sim_shipped_scenarios_methods_test
  sim/shipped_scenarios_methods_test.cc LIBS furrow::io)
furrow_add_test(sim_realtime_pacer_test sim/realtime_pacer_test.cc
  LIBS furrow::sim)
furrow_add_test(dse_parameter_range_test dse/parameter_range_test.cc
  LIBS furrow::dse)
furrow_add_test(dse_search_test dse/search_test.cc LIBS furrow::dse)
furrow_add_test(dse_design_space_test dse/design_space_test.cc LIBS furrow::dse)
furrow_add_test(dse_criterion_test dse/criterion_test.cc LIBS furrow::dse)
furrow_add_test(dse_task_pool_test dse/task_pool_test.cc LIBS furrow::dse)
furrow_add_test(dse_study_test dse/study_test.cc LIBS furrow::dse)
furrow_add_test(dse_run_codec_test dse/run_codec_test.cc LIBS furrow::dse)
furrow_add_test(io_scenario_loader_test io/scenario_loader_test.cc
  LIBS furrow::io)
furrow_add_test(lcm_lcm_bridge_test lcm/lcm_bridge_test.cc LIBS furrow::lcm)
add_dependencies(lcm_lcm_bridge_test furrow)
furrow_add_test(lcm_contract_messages_test lcm/contract_messages_test.cc
  LIBS furrow::lcm furrow::io)
furrow_add_test(lcm_message_catalog_test lcm/message_catalog_test.cc
  LIBS furrow::lcm)
furrow_add_test(lcm_message_fields_test lcm/message_fields_test.cc
  LIBS furrow::lcm)
furrow_add_test(lcm_event_log_test lcm/event_log_test.cc LIBS furrow::lcm)
furrow_add_test(deploy_controller_node_test deploy/controller_node_test.cc
  LIBS furrow::sil furrow::io)
furrow_add_test(deploy_replay_test deploy/replay_test.cc
  LIBS furrow::sil furrow::io)
# The Java types jar (built when a JDK is found) holds every message type,
# and scripts/lcm_spy.sh finds it or says clearly that it is missing.
if(FURROW_LCMTYPES_JAR)
  find_package(Java QUIET COMPONENTS Runtime)
  add_test(NAME lcm_types_jar_has_every_type
    COMMAND ${Java_JAVA_EXECUTABLE} -cp ${LCM_JAR}:${FURROW_LCMTYPES_JAR}
            lcm.util.ClassDiscoverer)
  set_tests_properties(lcm_types_jar_has_every_type PROPERTIES
    PASS_REGULAR_EXPRESSION "furrow_lcm\\.vision_t"
    TIMEOUT 60)
  add_test(NAME lcm_spy_script_dry_run
    COMMAND ${CMAKE_COMMAND} -E env FURROW_LCMTYPES_JAR=${FURROW_LCMTYPES_JAR}
            ${PROJECT_SOURCE_DIR}/scripts/lcm_spy.sh --dry-run memq://)
  set_tests_properties(lcm_spy_script_dry_run PROPERTIES
    PASS_REGULAR_EXPRESSION "lcm\\.spy\\.Spy --lcm-url memq://")
endif()
add_test(NAME lcm_spy_script_missing_jar
  COMMAND ${CMAKE_COMMAND} -E env FURROW_LCMTYPES_JAR=/nonexistent/x.jar
          ${PROJECT_SOURCE_DIR}/scripts/lcm_spy.sh --dry-run)
set_tests_properties(lcm_spy_script_missing_jar PROPERTIES
  PASS_REGULAR_EXPRESSION "no Furrow types jar at /nonexistent/x.jar")
furrow_add_test(apps_furrow_cli_test apps/furrow_cli_test.cc LIBS furrow::io nlohmann_json::nlohmann_json)
add_dependencies(apps_furrow_cli_test furrow)
# furrow plot and furrow report: bad input, the script lookup, a real run.
furrow_add_test(apps_furrow_report_cli_test apps/furrow_report_cli_test.cc LIBS furrow::core)
add_dependencies(apps_furrow_report_cli_test furrow)
furrow_add_test(apps_validate_run_agreement_test apps/validate_run_agreement_test.cc LIBS furrow::io)
add_dependencies(apps_validate_run_agreement_test furrow)

# The installed package: outside projects find furrow and link
# furrow::control (test/cmake/consumer), furrow::deploy
# (test/cmake/consumer_deploy) and furrow::sim with furrow::sil
# (test/cmake/consumer_sim).
add_test(NAME cmake_find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/consumer_test.cmake)
set_tests_properties(cmake_find_package_consumer PROPERTIES TIMEOUT 600)

# The embedded controller library builds with Eigen alone.
add_test(NAME cmake_control_only_build
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/control_only_test.cmake)
set_tests_properties(cmake_control_only_build PROPERTIES TIMEOUT 600)
furrow_add_test(io_csv_table_test io/csv_table_test.cc LIBS furrow::io)
furrow_add_test(sim_path_comparison_test sim/path_comparison_test.cc
  LIBS furrow::sim)
furrow_add_test(plant_dynamic_bicycle_test plant/dynamic_bicycle_test.cc
  LIBS furrow::sim)
furrow_add_test(plant_four_wheel_vehicle_test plant/four_wheel_vehicle_test.cc
  LIBS furrow::sim)
furrow_add_test(plant_tyre_test plant/tyre_test.cc LIBS furrow::sim)
furrow_add_test(plant_joint_motion_test plant/joint_motion_test.cc LIBS furrow::plant)
furrow_add_test(plant_collision_test plant/collision_test.cc LIBS furrow::plant)
furrow_add_test(plant_terrain_test plant/terrain_test.cc LIBS furrow::sim)
furrow_add_test(plant_differential_drive_test plant/differential_drive_test.cc
  LIBS furrow::sim)
# Every model's double right-hand side, bit for bit, against a table
# recorded before the right-hand sides became templates; the program that
# printed the table is kept (and built) alongside.
furrow_add_test(plant_rhs_golden_test plant/plant_rhs_golden_test.cc
  LIBS furrow::plant)
add_executable(plant_golden_record plant/plant_golden_record.cc)
target_link_libraries(plant_golden_record PRIVATE furrow::plant)
furrow_set_warnings(plant_golden_record)
# Plant::Jacobian (automatic differentiation) against central differences.
furrow_add_test(plant_jacobian_test plant/plant_jacobian_test.cc
  LIBS furrow::plant)
furrow_add_test(io_config_scenarios_test io/config_scenarios_test.cc
  LIBS furrow::io)
furrow_add_test(sim_feeding_arms_test sim/feeding_arms_test.cc LIBS furrow::io)
furrow_add_test(sim_arm_plant_test sim/arm_plant_test.cc LIBS furrow::sim)
furrow_add_test(control_feeding_arms_test control/feeding_arms_test.cc LIBS furrow::control)
# One YAML document per file, quotes closed (located errors otherwise).
furrow_add_test(io_yaml_documents_test io/yaml_documents_test.cc LIBS furrow::io)
# The files a scenario names: located errors at the key and the row.
furrow_add_test(io_scenario_files_test io/scenario_files_test.cc LIBS furrow::io)
furrow_add_test(io_urdf_vehicle_test io/urdf_vehicle_test.cc LIBS furrow::io)
# ReadUrdfVehicle (no urdfdom) against LoadUrdfVehicle (urdfdom), field by
# field and bit for bit, and the reader's own errors.
# The controller process's scenario reading against the simulator's.
furrow_add_test(config_mission_loader_test config/mission_loader_test.cc
  LIBS furrow::config furrow::io)
furrow_add_test(config_urdf_arms_test config/urdf_arms_test.cc LIBS furrow::config)
furrow_add_test(config_urdf_description_test config/urdf_description_test.cc
  LIBS furrow::config furrow::io)
furrow_add_test(estimation_ekf_localizer_test estimation/ekf_localizer_test.cc
  LIBS furrow::control)
furrow_add_test(world_world_test world/world_test.cc LIBS furrow::plant)
furrow_add_test(sensors_sensors_test sensors/sensors_test.cc LIBS furrow::sim)
furrow_add_test(io_scenario_sections_test io/scenario_sections_test.cc
  LIBS furrow::io)
furrow_add_test(io_scenario_overrides_test io/scenario_overrides_test.cc LIBS furrow::io)
furrow_add_test(control_route_test control/route_test.cc LIBS furrow::control)
furrow_add_test(control_path_trackers_test control/path_trackers_test.cc
  LIBS furrow::sim)
furrow_add_test(control_coverage_test control/coverage_test.cc LIBS furrow::control)
furrow_add_test(control_field_test control/field_test.cc LIBS furrow::control)
furrow_add_test(config_geojson_field_test config/geojson_field_test.cc
  LIBS furrow::config)
furrow_add_test(control_cell_decomposition_test control/cell_decomposition_test.cc
  LIBS furrow::control)
furrow_add_test(control_arm_ik_test control/arm_ik_test.cc LIBS furrow::control)
furrow_add_test(control_speed_control_test control/speed_control_test.cc
  LIBS furrow::control)
furrow_add_test(control_feeding_test control/feeding_test.cc LIBS furrow::control)
furrow_add_test(estimation_wheel_radius_estimator_test
  estimation/wheel_radius_estimator_test.cc LIBS furrow::control)

# scripts/plot_study.py (`furrow plot`) on synthetic study directories, with
# the plotting venv's Python. The venv is looked for when the test runs: a
# missing one fails the test and says how to make it (never a silent skip).
if(DEFINED ENV{FURROW_VENV} AND NOT "$ENV{FURROW_VENV}" STREQUAL "")
  set(FURROW_PLOT_VENV "$ENV{FURROW_VENV}")
else()
  set(FURROW_PLOT_VENV "${PROJECT_SOURCE_DIR}/.venv-plot")
endif()
# docs/architecture.md's picture, tables and layering against CMakeLists.txt
# and every #include of the sources.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture_doc
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/test/scripts/architecture_doc_test.py
          ${CMAKE_SOURCE_DIR})

add_test(NAME scripts.plot_study
  COMMAND sh -c "if [ -x \"$0\" ]; then exec \"$0\" \"$1\"; fi; echo \"scripts.plot_study: FAILED: no plotting venv (no $0): run scripts/setup_plot_env.sh\" >&2; exit 1"
    ${FURROW_PLOT_VENV}/bin/python ${CMAKE_SOURCE_DIR}/test/scripts/plot_study_test.py
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.plot_study PROPERTIES TIMEOUT 300)
# scripts/plot_run.py (`furrow plot RUN_DIR`) and scripts/report.py
# (`furrow report`) on synthetic run directories and a synthetic study.
add_test(NAME scripts.plot_run
  COMMAND sh -c "if [ -x \"$0\" ]; then exec \"$0\" \"$1\"; fi; echo \"scripts.plot_run: FAILED: no plotting venv (no $0): run scripts/setup_plot_env.sh\" >&2; exit 1"
    ${FURROW_PLOT_VENV}/bin/python ${CMAKE_SOURCE_DIR}/test/scripts/plot_run_test.py
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.plot_run PROPERTIES TIMEOUT 300)
# Every shipped scenario and the ASuBot study through `furrow run`/`study`
# and `furrow report`, each report.html opened in headless Chromium: no
# console error, the headings and one inline image per figure, a drawn
# screenshot (kept in test/report_render/screenshots). Chromium is needed
# (scripts/install_deps.sh): without it the test fails and says so.
add_test(NAME report_render_chromium
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/test/scripts/report_render_test.py
    $<TARGET_FILE:furrow> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test/report_render
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(report_render_chromium PROPERTIES TIMEOUT 600 PROCESSORS 2
  ENVIRONMENT "FURROW_VENV=${FURROW_PLOT_VENV}")

# The Python package furrow (python/) in the project's venv, made by
# scripts/setup_python.sh (install_deps.sh runs it): the package against
# the command line and analytic results, then the examples. A missing venv
# fails the test and says how to make it.
if(DEFINED ENV{FURROW_PY_VENV} AND NOT "$ENV{FURROW_PY_VENV}" STREQUAL "")
  set(FURROW_PY_VENV_DIR "$ENV{FURROW_PY_VENV}")
else()
  set(FURROW_PY_VENV_DIR "${PROJECT_SOURCE_DIR}/.venv")
endif()
set(furrow_py_missing "echo \"no furrow venv (no $0): run scripts/setup_python.sh\" >&2; exit 1")
add_test(NAME python.furrow_package
  COMMAND sh -c "if [ -x \"$0\" ]; then exec \"$0\" \"$1\" \"$2\" \"$3\"; fi; ${furrow_py_missing}"
    ${FURROW_PY_VENV_DIR}/bin/python ${CMAKE_SOURCE_DIR}/test/python/furrow_package_test.py
    $<TARGET_FILE:furrow> ${PROJECT_SOURCE_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python.furrow_package PROPERTIES TIMEOUT 300)
add_test(NAME python.examples
  COMMAND sh -c "if [ -x \"$0\" ]; then exec \"$0\" \"$1\" \"$2\" \"$3\"; fi; ${furrow_py_missing}"
    ${FURROW_PY_VENV_DIR}/bin/python ${CMAKE_SOURCE_DIR}/test/python/examples_test.py
    $<TARGET_FILE:furrow> ${PROJECT_SOURCE_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python.examples PROPERTIES TIMEOUT 300)

# furrow study: --jobs independence, kill and resume, recorded failures.
furrow_add_test(apps_furrow_study_cli_test apps/furrow_study_cli_test.cc LIBS furrow::io)
add_dependencies(apps_furrow_study_cli_test furrow)
target_compile_definitions(apps_furrow_study_cli_test PRIVATE
  FURROW_TEST_WITH_MPI=$<BOOL:${FURROW_WITH_MPI}>)
# `mpirun -n N furrow study`: only in builds with MPI.
if(FURROW_WITH_MPI)
  furrow_add_test(apps_furrow_study_mpi_test apps/furrow_study_mpi_test.cc LIBS furrow::io)
  add_dependencies(apps_furrow_study_mpi_test furrow)
  target_compile_definitions(apps_furrow_study_mpi_test PRIVATE
    MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
# The Slurm batch script parses (bash -n: syntax only, nothing runs).
add_test(NAME slurm_study_script_parses
  COMMAND bash -n ${PROJECT_SOURCE_DIR}/scripts/slurm_study.sbatch)

# furrow-controller and furrow run --controller lcm, replay and spy as real
# processes over udpm:// on the loopback (each test on its own port).
furrow_add_test(apps_furrow_deploy_cli_test apps/furrow_deploy_cli_test.cc
  LIBS furrow::lcm nlohmann_json::nlohmann_json)
add_dependencies(apps_furrow_deploy_cli_test furrow furrow-controller)
target_compile_definitions(apps_furrow_deploy_cli_test PRIVATE
  FURROW_CONTROLLER_CLI="$<TARGET_FILE:furrow-controller>")

# The study journal (resume) and the study directory's outputs, on a small
# study whose runs are stood in for (io/study_fixture.h).
furrow_add_test(io_study_journal_test io/study_journal_test.cc LIBS furrow::io)
furrow_add_test(io_study_outputs_test io/study_outputs_test.cc LIBS furrow::io nlohmann_json::nlohmann_json)

# Unit tests of their own for what the whole-scenario tests exercise only
# through runs: the mission controller, the EKF tracking controller, reader
# health, the remote mission (over memq://) and the run output writers.
furrow_add_test(control_mission_controller_test
  control/mission_controller_test.cc LIBS furrow::control)
furrow_add_test(control_ekf_tracker_controller_test
  control/ekf_tracker_controller_test.cc LIBS furrow::control)
furrow_add_test(estimation_reader_health_test
  estimation/reader_health_test.cc LIBS furrow::control)
furrow_add_test(deploy_software_in_the_loop_test
  deploy/software_in_the_loop_test.cc LIBS furrow::sil)
furrow_add_test(io_outputs_test io/outputs_test.cc LIBS furrow::io nlohmann_json::nlohmann_json)
furrow_add_test(io_run_files_test io/run_files_test.cc LIBS furrow::io nlohmann_json::nlohmann_json)
