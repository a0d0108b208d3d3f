# comand_bench_eval: FID and the whole metric pass against
# ../shared/bench/metrics_ref.py (numpy + scipy) in the same run.
add_executable(comand_bench_eval bench_eval.cc)
target_link_libraries(comand_bench_eval PRIVATE comand_eval)
target_compile_options(comand_bench_eval PRIVATE -Wall -Wextra)
target_compile_definitions(comand_bench_eval PRIVATE
  COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
