# Helpers shared by Furrow's CMake files.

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
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_LINKS}
                                  PRIVATE ${ARG_PRIVATE_LINKS})
  furrow_set_warnings(${target})
endfunction()

# furrow_lcm_types(<target> <file.lcm>...): runs lcm-gen -x on the message
# definitions at build time and makes an INTERFACE target carrying the
# generated C++ headers (include as <furrow_lcm/name.hpp>).
function(furrow_lcm_types target)
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/lcmtypes)
  set(headers)
  foreach(lcm_file ${ARGN})
    get_filename_component(abs ${lcm_file} ABSOLUTE)
    get_filename_component(name ${lcm_file} NAME_WE)
    set(hpp ${out_dir}/furrow_lcm/${name}.hpp)
    add_custom_command(OUTPUT ${hpp}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
      COMMAND ${LCM_GEN_EXECUTABLE} -x --cpp-hpath ${out_dir} ${abs}
      DEPENDS ${abs}
      COMMENT "lcm-gen -x ${lcm_file}")
    list(APPEND headers ${hpp})
  endforeach()
  add_custom_target(${target}_gen DEPENDS ${headers})
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_gen)
  target_include_directories(${target} INTERFACE
    $<BUILD_INTERFACE:${out_dir}>)
  target_link_libraries(${target} INTERFACE LCM::lcm)
endfunction()
