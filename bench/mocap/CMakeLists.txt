# comand_bench_mocap: load + FK + map + resample of the Bandai clips.
add_executable(comand_bench_mocap bench_mocap.cc)
target_link_libraries(comand_bench_mocap PRIVATE comand_mocap OpenMP::OpenMP_CXX)
target_compile_options(comand_bench_mocap PRIVATE -Wall -Wextra)
target_compile_definitions(comand_bench_mocap PRIVATE COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
