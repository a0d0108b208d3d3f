# comand_bench_pae: PAE training-step timings against pae_reference.py
# (models.md §9); reuses the torch PCH.
add_executable(comand_bench_pae bench_pae.cc)
target_link_libraries(comand_bench_pae PRIVATE comand_torch glog::glog)
target_compile_options(comand_bench_pae PRIVATE -Wall -Wextra)
target_compile_definitions(comand_bench_pae PRIVATE
  COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# REUSE_FROM needs the PCH owner's flags, -fPIC included (style.md §13);
# the POSITION_INDEPENDENT_CODE property would give an executable -fPIE.
target_compile_options(comand_bench_pae PRIVATE -fPIC)
target_precompile_headers(comand_bench_pae REUSE_FROM comand_torch_pch)

# comand_bench_transformer: L2M / T2L training-step timings against
# pae_reference.py temos (models.md §9); reuses the torch PCH.
add_executable(comand_bench_transformer bench_transformer.cc)
target_link_libraries(comand_bench_transformer PRIVATE comand_torch glog::glog)
target_compile_options(comand_bench_transformer PRIVATE -Wall -Wextra -fPIC)
target_compile_definitions(comand_bench_transformer PRIVATE
  COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_precompile_headers(comand_bench_transformer REUSE_FROM comand_torch_pch)
