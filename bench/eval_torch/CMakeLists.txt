# comand_bench_eval_torch: evaluator embeddings per second against the Python
# reference (tests/eval/torch/evaluator_reference.py); reuses the torch PCH.
add_executable(comand_bench_eval_torch bench_eval_torch.cc)
target_link_libraries(comand_bench_eval_torch PRIVATE comand_eval_torch glog::glog)
target_compile_options(comand_bench_eval_torch PRIVATE -Wall -Wextra)
target_compile_definitions(comand_bench_eval_torch PRIVATE
  COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# REUSE_FROM needs the PCH owner's flags, -fPIC included (style.md §13).
target_compile_options(comand_bench_eval_torch PRIVATE -fPIC)
target_precompile_headers(comand_bench_eval_torch REUSE_FROM comand_torch_pch)
