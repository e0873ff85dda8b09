# FindLCM: locates Lightweight Communications and Marshalling (LCM).
# Debian's liblcm-dev ships no CMake config file, so this module finds the
# header, the library and the lcm-gen code generator.
#
# Result variables: LCM_FOUND, LCM_INCLUDE_DIRS, LCM_LIBRARIES,
#   LCM_GEN_EXECUTABLE, LCM_JAR (lcm.jar, if liblcm-java is installed),
#   LCM_VERSION (from lcm-gen --version when available).
# Imported target: LCM::lcm.

find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp)
find_library(LCM_LIBRARY NAMES lcm)
find_program(LCM_GEN_EXECUTABLE lcm-gen)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java)

if(LCM_GEN_EXECUTABLE)
  execute_process(COMMAND ${LCM_GEN_EXECUTABLE} --version
    OUTPUT_VARIABLE _lcm_ver_out ERROR_QUIET RESULT_VARIABLE _lcm_ver_rc)
  string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" LCM_VERSION "${_lcm_ver_out}")
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(LCM
  REQUIRED_VARS LCM_LIBRARY LCM_INCLUDE_DIR LCM_GEN_EXECUTABLE
  VERSION_VAR LCM_VERSION)

if(LCM_FOUND)
  set(LCM_INCLUDE_DIRS ${LCM_INCLUDE_DIR})
  set(LCM_LIBRARIES ${LCM_LIBRARY})
  if(NOT TARGET LCM::lcm)
    add_library(LCM::lcm UNKNOWN IMPORTED)
    set_target_properties(LCM::lcm PROPERTIES
      IMPORTED_LOCATION "${LCM_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${LCM_INCLUDE_DIR}")
  endif()
endif()
mark_as_advanced(LCM_INCLUDE_DIR LCM_LIBRARY LCM_GEN_EXECUTABLE LCM_JAR)
