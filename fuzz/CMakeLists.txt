# libFuzzer harnesses, one per reader of untrusted input (FURROW_FUZZ=ON,
# clang). The libraries are instrumented with -fsanitize=fuzzer-no-link by
# the top-level CMakeLists.txt; these executables link libFuzzer's main.
# scripts/fuzz.sh seeds and runs them.

# furrow_add_fuzzer(<name> LIBS ...): fuzz/<name>.cc as a libFuzzer program.
function(furrow_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE
    FURROW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  furrow_set_warnings(${name})
endfunction()

furrow_add_fuzzer(scenario_loader_fuzz LIBS furrow::io furrow::config)
furrow_add_fuzzer(study_loader_fuzz LIBS furrow::io)
furrow_add_fuzzer(command_csv_fuzz LIBS furrow::io)
furrow_add_fuzzer(urdf_reader_fuzz LIBS furrow::io furrow::config)
furrow_add_fuzzer(lcm_decoders_fuzz LIBS furrow::lcm)
furrow_add_fuzzer(event_log_fuzz LIBS furrow::deploy furrow::config)
furrow_add_fuzzer(geojson_field_fuzz LIBS furrow::config)

# The harnesses on their own, without the tests: cmake --build . -t fuzzers
add_custom_target(fuzzers DEPENDS scenario_loader_fuzz study_loader_fuzz
  command_csv_fuzz urdf_reader_fuzz lcm_decoders_fuzz event_log_fuzz
  geojson_field_fuzz)
