# Installs Furrow from BINARY_DIR into a scratch prefix, then configures,
# builds and runs test/cmake/consumer against it. Fails if the consumer's
# link line pulls any simulator dependency into furrow::control (Eigen and
# Ceres are the controller library's own). Then the same for
# test/cmake/consumer_deploy (furrow::deploy: the controller node, which may
# add LCM and nothing else), and for test/cmake/consumer_sim (furrow::sim,
# furrow::io and furrow::sil from find_package(furrow COMPONENTS sim): it
# runs a shipped scenario for two seconds).
set(work ${BINARY_DIR}/consumer_test)
file(REMOVE_RECURSE ${work})
set(prefix ${work}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/test/cmake/consumer -B ${work}/build
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${work}/build --verbose)
set(build_log "${last_out}")
foreach(dep sundials yaml-cpp urdfdom nlopt liblcm libfcl)
  string(FIND "${build_log}" "${dep}" pos)
  if(NOT pos EQUAL -1)
    message(FATAL_ERROR "furrow::control pulled in '${dep}':\n${build_log}")
  endif()
endforeach()
run(${work}/build/consumer)
message(STATUS "consumer: ${last_out}")

run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/test/cmake/consumer_deploy
    -B ${work}/build_deploy -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${work}/build_deploy --verbose)
set(build_log "${last_out}")
foreach(dep sundials yaml-cpp urdfdom nlopt libfcl)
  string(FIND "${build_log}" "${dep}" pos)
  if(NOT pos EQUAL -1)
    message(FATAL_ERROR "furrow::deploy pulled in '${dep}':\n${build_log}")
  endif()
endforeach()
string(FIND "${build_log}" "liblcm" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "furrow::deploy did not link LCM:\n${build_log}")
endif()
run(${work}/build_deploy/deploy_consumer)
message(STATUS "deploy consumer: ${last_out}")

# The installed furrow-controller: the deployable process links the
# controller library, LCM, yaml-cpp (its scenario reader) and PROJ (a
# GeoJSON field in WGS84 or another CRS to the local frame), and none of
# the simulator's libraries.
find_program(READELF readelf REQUIRED)
run(${READELF} -d ${prefix}/bin/furrow-controller)
set(needed "${last_out}")
foreach(dep sundials nlopt urdfdom console_bridge tinyxml libfcl libccd)
  string(FIND "${needed}" "${dep}" pos)
  if(NOT pos EQUAL -1)
    message(FATAL_ERROR "furrow-controller links '${dep}':\n${needed}")
  endif()
endforeach()
foreach(dep liblcm libyaml-cpp libproj)
  string(FIND "${needed}" "${dep}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "furrow-controller does not link '${dep}':\n${needed}")
  endif()
endforeach()
message(STATUS "furrow-controller links control + LCM + yaml-cpp + PROJ only")

run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/test/cmake/consumer_sim
    -B ${work}/build_sim -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${work}/build_sim)
run(${work}/build_sim/sim_consumer
    ${SOURCE_DIR}/config/scenarios/lego_tractor.yaml ${work}/sim_consumer.lcmlog)
message(STATUS "sim consumer: ${last_out}")

# The installed data files (share/furrow): every example scenario and study
# validates from the prefix with the installed furrow, one runs there, and
# the message definitions and the lcm-spy jar are in place.
set(share ${prefix}/share/furrow)
foreach(f scripts/plot_study.py scripts/requirements-plot.txt scripts/setup_plot_env.sh
          scripts/lcm_spy.sh lcmtypes/vehicle_state_t.lcm lcmtypes/command_t.lcm
          config/scenarios/lego_tractor.yaml config/vehicles/lego_nxt.yaml
          config/studies/asubot_speed_cg.yaml)
  if(NOT EXISTS ${share}/${f})
    message(FATAL_ERROR "not installed: ${share}/${f}")
  endif()
endforeach()
file(GLOB installed_configs ${share}/config/scenarios/*.yaml ${share}/config/studies/*.yaml)
list(LENGTH installed_configs n_configs)
if(n_configs LESS 10)
  message(FATAL_ERROR "only ${n_configs} example configs under ${share}/config")
endif()
foreach(f ${installed_configs})
  run(${prefix}/bin/furrow validate ${f})
endforeach()
run(${prefix}/bin/furrow run ${share}/config/scenarios/lego_coverage.yaml
    --out ${work}/installed_run --duration 20 --quiet)
foreach(f trace.csv summary.json route.csv columns.json coverage.json)
  if(NOT EXISTS ${work}/installed_run/${f})
    message(FATAL_ERROR "the installed furrow run wrote no ${f}")
  endif()
endforeach()
run(${share}/scripts/lcm_spy.sh --dry-run)
string(FIND "${last_out}" "${share}/java/furrow_lcmtypes.jar" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "the installed lcm_spy.sh does not use the installed jar:\n${last_out}")
endif()
message(STATUS "share/furrow: ${n_configs} example configs validate; a run from the prefix wrote its files")

# An installed furrow plots and reports with the installed scripts: the
# report names the copy of report.py that made it.
unset(ENV{FURROW_DATA_DIR})
run(${prefix}/bin/furrow report ${work}/installed_run)
if(NOT EXISTS ${work}/installed_run/report.html)
  message(FATAL_ERROR "the installed furrow report wrote no report.html")
endif()
file(READ ${work}/installed_run/report.html report_html)
string(FIND "${report_html}" "content=\"furrow report (${share}/scripts/report.py)\"" pos)
if(pos EQUAL -1)
  string(REGEX MATCH "<meta name=\"generator\"[^>]*>" generator "${report_html}")
  message(FATAL_ERROR "the installed furrow report did not use ${share}/scripts/report.py: ${generator}")
endif()
message(STATUS "the installed furrow report used ${share}/scripts/report.py")
