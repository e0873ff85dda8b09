# FurrowJavac.cmake: compiles every .java file under SRC_DIR into OUT_DIR
# (cmake -DJAVAC=... -DCLASSPATH=... -DSRC_DIR=... -DOUT_DIR=... -P), since
# the generated file names are only known after lcm-gen has run. Fails the
# build on a javac error.
file(GLOB_RECURSE sources ${SRC_DIR}/*.java)
if(NOT sources)
  message(FATAL_ERROR "no Java sources under ${SRC_DIR}")
endif()
execute_process(
  COMMAND ${JAVAC} -encoding UTF-8
          -cp ${CLASSPATH} -d ${OUT_DIR} ${sources}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "javac failed (${rc})")
endif()
