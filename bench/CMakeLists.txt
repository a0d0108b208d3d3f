# Benchmark programs, one folder each; `make bench` runs them (scripts/bench.sh).
foreach(suite motion mocap synth core stages clusters ik eval torch eval_torch matching)
  # The libtorch benchmarks exist only when the torch stages are built.
  if(suite MATCHES "torch$" AND NOT TARGET comand_torch)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
