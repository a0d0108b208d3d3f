# Fuzzing (issue #9): one libFuzzer target per parser of outside input.
# The targets' bodies (fuzz_<name>.cc) also build into the regular test
# binary, which runs the committed crash inputs of regressions/<name>/
# through them; the fuzzer executables exist only with COMAND_FUZZ=ON
# (`make fuzz`, clang).
set(COMAND_FUZZ_NAMES
  npy bvh bvh_gzip captions captions_tsv config timeline
  word_vectors word_vectors_json hdf5_reader)
# What each target links besides comand_fuzz_support.
set(fuzz_deps_npy comand_core)
set(fuzz_deps_bvh comand_mocap)
set(fuzz_deps_bvh_gzip comand_mocap)
set(fuzz_deps_captions comand_text)
set(fuzz_deps_captions_tsv comand_text)
set(fuzz_deps_config comand_engine)
set(fuzz_deps_timeline comand_matching)
set(fuzz_deps_word_vectors comand_text)
set(fuzz_deps_word_vectors_json comand_text)
set(fuzz_deps_hdf5_reader comand_core)

add_library(comand_fuzz_support STATIC fuzz_target.cc hdf5_fuzz_file.cc)
target_include_directories(comand_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(comand_fuzz_support
  PUBLIC comand_core glog::glog
  PRIVATE comand_hdf5)

set(fuzz_sources)
set(fuzz_deps)
foreach(name ${COMAND_FUZZ_NAMES})
  list(APPEND fuzz_sources fuzz_${name}.cc)
  list(APPEND fuzz_deps ${fuzz_deps_${name}})
endforeach()
comand_add_test(NAME comand_fuzz_regression_tests LABEL fuzz
  SRCS fuzz_regression_test.cc ${fuzz_sources}
  DEPS comand_fuzz_support ${fuzz_deps})
target_compile_definitions(comand_fuzz_regression_tests PRIVATE
  COMAND_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/regressions")

if(COMAND_FUZZ)
  set(fuzzers)
  foreach(name ${COMAND_FUZZ_NAMES})
    add_executable(fuzz_${name} fuzz_${name}.cc)
    target_compile_definitions(fuzz_${name} PRIVATE COMAND_FUZZ_MAIN)
    target_compile_options(fuzz_${name} PRIVATE -Wall -Wextra)
    target_link_libraries(fuzz_${name} PRIVATE
      comand_fuzz_support ${fuzz_deps_${name}})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${name} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
    list(APPEND fuzzers fuzz_${name})
  endforeach()
  # `cmake --build build-fuzz --target comand_fuzzers` builds them all.
  add_custom_target(comand_fuzzers DEPENDS ${fuzzers})
endif()
