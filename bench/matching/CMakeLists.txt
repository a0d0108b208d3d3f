# comand_bench_matching: FLANN against exact matching on a database of the
# HumanML3D size (models.md §5).
add_executable(comand_bench_matching bench_matching.cc)
target_link_libraries(comand_bench_matching PRIVATE comand_matching)
target_compile_options(comand_bench_matching PRIVATE -Wall -Wextra)
