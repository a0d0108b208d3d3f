# Benchmark programs, one folder each; `make bench` runs them (scripts/bench.sh).
foreach(suite motion mocap synth core stages)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
