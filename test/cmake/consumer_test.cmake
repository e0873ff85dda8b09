# Installs Furrow from BINARY_DIR into a scratch prefix, then configures,
# builds and runs test/cmake/consumer against it. Fails if the consumer's
# link line pulls any simulator dependency into furrow::control (Eigen and
# Ceres are the controller library's own).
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
foreach(dep sundials yaml-cpp urdfdom nlopt liblcm)
  string(FIND "${build_log}" "${dep}" pos)
  if(NOT pos EQUAL -1)
    message(FATAL_ERROR "furrow::control pulled in '${dep}':\n${build_log}")
  endif()
endforeach()
run(${work}/build/consumer)
message(STATUS "consumer: ${last_out}")
