include(StageTable)

# Helpers shared by every module's CMakeLists: one static library per module,
# one GoogleTest binary per module (style.md §2, §12, §13).

# comand_add_library(NAME n SRCS ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
function(comand_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${ARG_NAME} STATIC ${ARG_SRCS})
  target_include_directories(${ARG_NAME} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${ARG_NAME}
    PUBLIC ${ARG_PUBLIC_DEPS}
    PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_options(${ARG_NAME} PRIVATE -Wall -Wextra)
  # Static libraries end up inside the torch plugin (a shared object).
  set_target_properties(${ARG_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# comand_add_test(NAME n LABEL l SRCS ... DEPS ... [TIMEOUT s])
function(comand_add_test)
  cmake_parse_arguments(ARG "" "NAME;LABEL;TIMEOUT" "SRCS;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} comand_testing GTest::gtest_main)
  target_compile_options(${ARG_NAME} PRIVATE -Wall -Wextra)
  target_compile_definitions(${ARG_NAME} PRIVATE
    COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COMAND_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${ARG_NAME}
    PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

# comand_add_torch_library(NAME n SRCS ... PUBLIC_DEPS ... PRIVATE_DEPS ...):
# a library that includes libtorch headers, reusing the one precompiled
# header (comand_torch_pch, top-level CMakeLists.txt). Only torch/ sub-targets, eval/torch and
# stages/nn use it.
function(comand_add_torch_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  comand_add_library(NAME ${ARG_NAME} SRCS ${ARG_SRCS}
    PUBLIC_DEPS ${ARG_PUBLIC_DEPS} torch OpenMP::OpenMP_CXX
    PRIVATE_DEPS ${ARG_PRIVATE_DEPS})
  target_precompile_headers(${ARG_NAME} REUSE_FROM comand_torch_pch)
endfunction()
