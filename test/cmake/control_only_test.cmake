# Configures and builds Furrow with FURROW_CONTROL_ONLY=ON in a scratch tree:
# the embedded controller library (furrow::core + furrow::control) must build
# with Eigen and Ceres alone (no SUNDIALS, NLopt, urdfdom, yaml-cpp, LCM,
# CLI11 or FCL). Fails if that configuration looks for any
# simulator dependency.
set(work ${BINARY_DIR}/control_only_test)
file(REMOVE_RECURSE ${work})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${work} -G Ninja
                        -DFURROW_CONTROL_ONLY=ON -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "control-only configure failed:\n${out}\n${err}")
endif()
file(READ ${work}/CMakeCache.txt cache)
foreach(dep SUNDIALS NLopt urdfdom yaml-cpp LCM CLI11 fcl)
  string(REGEX MATCH "(^|\n)${dep}_DIR:[^\n]*" hit "${cache}")
  if(hit AND NOT hit MATCHES "NOTFOUND")
    message(FATAL_ERROR "control-only configure looked up ${dep}: ${hit}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${work}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "control-only build failed:\n${out}\n${err}")
endif()
foreach(lib libfurrow_core.a libfurrow_control.a)
  if(NOT EXISTS ${work}/${lib})
    message(FATAL_ERROR "control-only build did not produce ${lib}")
  endif()
endforeach()
message(STATUS "control-only build: ok")
