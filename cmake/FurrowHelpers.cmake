# Helpers shared by Furrow's CMake files.

set(FURROW_HELPERS_DIR ${CMAKE_CURRENT_LIST_DIR})

# furrow_set_warnings(<target>): the project's warning flags, on one target.
function(furrow_set_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE
      -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
      -Wnon-virtual-dtor -Woverloaded-virtual)
  elseif(MSVC)
    target_compile_options(${target} PRIVATE /W4)
  endif()
endfunction()

# furrow_add_library(<layer> SOURCES ... [PUBLIC_LINKS ...] [PRIVATE_LINKS ...])
# Creates furrow_<layer> with the alias furrow::<layer>, exported as
# furrow::<layer>, C++20, public headers under include/.
function(furrow_add_library layer)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LINKS;PRIVATE_LINKS" ${ARGN})
  set(target furrow_${layer})
  add_library(${target} ${ARG_SOURCES})
  add_library(furrow::${layer} ALIAS ${target})
  set_target_properties(${target} PROPERTIES
    EXPORT_NAME ${layer}
    OUTPUT_NAME furrow_${layer}
    POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # libm functions as pure functions (Furrow never reads errno): the
  # compiler may reuse a tan() or inline a sqrt() in the right-hand sides;
  # the values are the same.
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -fno-math-errno)
  endif()
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_LINKS}
                                  PRIVATE ${ARG_PRIVATE_LINKS})
  furrow_set_warnings(${target})
endfunction()

# furrow_lcm_types(<target> <file.lcm>...): runs lcm-gen -x on the message
# definitions at build time and makes an INTERFACE target carrying the
# generated C++ headers (include as <furrow_lcm/name.hpp>; --cpp-std c++11
# makes .lcm constants `static constexpr`, so they can be ODR-used).
#
# When a JDK (javac, jar) and LCM's lcm.jar (LCM_JAR, from FindLCM) are
# found, it also builds ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/<target>.jar
# (lcm-gen -j, javac, jar) in the default build, for lcm-spy
# (scripts/lcm_spy.sh); the jar's path is in the cache variable
# <TARGET>_JAR. Without Java the jar is skipped with a configure message:
# the C++ build never needs Java.
function(furrow_lcm_types target)
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/lcmtypes)
  set(headers)
  set(abs_files)
  foreach(lcm_file ${ARGN})
    get_filename_component(abs ${lcm_file} ABSOLUTE)
    get_filename_component(name ${lcm_file} NAME_WE)
    set(hpp ${out_dir}/furrow_lcm/${name}.hpp)
    add_custom_command(OUTPUT ${hpp}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
      COMMAND ${LCM_GEN_EXECUTABLE} -x --cpp-std c++11 --cpp-hpath ${out_dir}
              ${abs}
      DEPENDS ${abs}
      COMMENT "lcm-gen -x ${lcm_file}")
    list(APPEND headers ${hpp})
    list(APPEND abs_files ${abs})
  endforeach()
  add_custom_target(${target}_gen DEPENDS ${headers})
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_gen)
  # SYSTEM: the generated code does not pass our warning flags (-Wpedantic,
  # -Wconversion), and it is not ours to fix.
  target_include_directories(${target} SYSTEM INTERFACE
    $<BUILD_INTERFACE:${out_dir}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} INTERFACE LCM::lcm)
  # The generated headers, installed next to Furrow's own (furrow_lcm/).
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/furrow_lcm)

  # ---- optional Java jar (lcm-spy) ----
  find_package(Java QUIET COMPONENTS Development)
  string(TOUPPER ${target} upper)
  if(NOT Java_JAVAC_EXECUTABLE OR NOT Java_JAR_EXECUTABLE OR NOT LCM_JAR)
    set(why "")
    if(NOT Java_JAVAC_EXECUTABLE OR NOT Java_JAR_EXECUTABLE)
      set(why "no JDK found (javac and jar, e.g. default-jdk-headless)")
    endif()
    if(NOT LCM_JAR)
      if(why)
        string(APPEND why " and ")
      endif()
      string(APPEND why "no lcm.jar (liblcm-java)")
    endif()
    message(STATUS "LCM types: ${target}.jar (for lcm-spy) skipped: ${why}")
    set(${upper}_JAR "" CACHE INTERNAL "Jar of the generated LCM Java types")
    return()
  endif()
  set(java_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/lcmtypes_java)
  set(jar ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/${target}.jar)
  add_custom_command(OUTPUT ${jar}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${java_dir}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${java_dir}/src
            ${java_dir}/classes ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes
    COMMAND ${LCM_GEN_EXECUTABLE} -j --jpath ${java_dir}/src ${abs_files}
    COMMAND ${CMAKE_COMMAND}
            -DJAVAC=${Java_JAVAC_EXECUTABLE} -DCLASSPATH=${LCM_JAR}
            -DSRC_DIR=${java_dir}/src -DOUT_DIR=${java_dir}/classes
            -P ${FURROW_HELPERS_DIR}/FurrowJavac.cmake
    COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${java_dir}/classes .
    DEPENDS ${abs_files} ${FURROW_HELPERS_DIR}/FurrowJavac.cmake
    COMMENT "lcm-gen -j, javac, jar: ${target}.jar"
    VERBATIM)
  add_custom_target(${target}_jar ALL DEPENDS ${jar})
  set(${upper}_JAR ${jar} CACHE INTERNAL "Jar of the generated LCM Java types")
  message(STATUS "LCM types: ${target}.jar (for lcm-spy) at ${jar}")
endfunction()
