add_executable(furrow_bench furrow_bench.cc)
target_link_libraries(furrow_bench PRIVATE furrow::io furrow::sil
  benchmark::benchmark)
target_compile_definitions(furrow_bench PRIVATE
  FURROW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
furrow_set_warnings(furrow_bench)
