# comand_bench_kmeans: our k-means against scikit-learn's (models.md §6).
add_executable(comand_bench_kmeans bench_kmeans.cc)
target_link_libraries(comand_bench_kmeans PRIVATE comand_kmeans OpenMP::OpenMP_CXX)
target_compile_options(comand_bench_kmeans PRIVATE -Wall -Wextra)
target_compile_definitions(comand_bench_kmeans PRIVATE
  COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
