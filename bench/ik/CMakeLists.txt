# comand_bench_ik: analytic IK and Ceres IK timings on 196-frame sequences.
add_executable(comand_bench_ik bench_ik.cc)
target_link_libraries(comand_bench_ik PRIVATE comand_ik OpenMP::OpenMP_CXX)
target_compile_options(comand_bench_ik PRIVATE -Wall -Wextra)
target_compile_definitions(comand_bench_ik PRIVATE
  COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
