# comand_bench_motion: features + recover timings (humanml3d-format.md §6, §8).
add_executable(comand_bench_motion bench_motion.cc)
target_link_libraries(comand_bench_motion PRIVATE comand_motion OpenMP::OpenMP_CXX)
target_compile_options(comand_bench_motion PRIVATE -Wall -Wextra)
target_compile_definitions(comand_bench_motion PRIVATE
  COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
