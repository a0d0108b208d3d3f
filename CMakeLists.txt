cmake_minimum_required(VERSION 3.18)
# C is needed: FindHDF5 try-compiles a .c file (style.md §13).
project(comand VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(COMAND_WITH_TORCH "Build the libtorch stages (the on-demand plugin)" ON)
option(COMAND_BUILD_TESTS "Build the GoogleTest suites" ON)
option(COMAND_SANITIZE "Build with ASan+UBSan" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# ASan+UBSan for the unit tests (make test-asan): UB aborts the test instead
# of printing and going on. Under ASan, Eigen stops trusting malloc's 16-byte
# alignment and stores an offset before each block, while the uninstrumented
# Ceres frees the Eigen matrices it hands us with plain free() (and we free
# its): heap-buffer-overflow in handmade_aligned_free. ASan's malloc is
# 16-byte aligned on x86-64, so keep Eigen allocating as Ceres does.
set(COMAND_SANITIZER_EIGEN_DEFINE EIGEN_MALLOC_ALREADY_ALIGNED=1)
if(COMAND_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
  add_compile_definitions(${COMAND_SANITIZER_EIGEN_DEFINE})
endif()

# libFuzzer targets (tests/fuzz, `make fuzz`): every library is instrumented
# for coverage and ASan+UBSan; only the fuzzer executables link libFuzzer's
# main (-fsanitize=fuzzer, in tests/fuzz/CMakeLists.txt).
option(COMAND_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(COMAND_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "COMAND_FUZZ=ON needs clang (make fuzz uses clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
  add_compile_definitions(${COMAND_SANITIZER_EIGEN_DEFINE})
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ComandHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(glog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(Threads REQUIRED)

# The code version that stage caching compares: bump a stage's own version
# constant when its algorithm changes; this one covers the whole tree.
set(COMAND_CODE_VERSION "${PROJECT_VERSION}")

if(COMAND_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()

# HDF5 as one imported target (FindHDF5 of CMake 3.25 gives variables).
add_library(comand_hdf5 INTERFACE)
target_include_directories(comand_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(comand_hdf5 INTERFACE ${HDF5_LIBRARIES} ${HDF5_CXX_LIBRARIES})
target_compile_definitions(comand_hdf5 INTERFACE ${HDF5_DEFINITIONS})

# Dependencies point one way (style.md §2): core <- libraries <- stages <-
# engine and CLI. Each folder has its own CMakeLists.
add_subdirectory(pipeline/core)
add_subdirectory(pipeline/core/motion)
add_subdirectory(pipeline/core/synth)
add_subdirectory(pipeline/core/text)
add_subdirectory(pipeline/core/mocap)
if(COMAND_WITH_TORCH)
  find_package(Torch REQUIRED)
  # The libtorch precompiled header: one target owns it, every torch target
  # reuses it (style.md §13, comand_add_torch_library).
  add_library(comand_torch_pch STATIC ${PROJECT_SOURCE_DIR}/cmake/torch_pch.cc)
  target_link_libraries(comand_torch_pch PUBLIC torch OpenMP::OpenMP_CXX)
  set_target_properties(comand_torch_pch PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(comand_torch_pch PRIVATE -Wall -Wextra)
  target_precompile_headers(comand_torch_pch PRIVATE
    <torch/types.h>
    <torch/nn/module.h>
    <torch/nn/modules/conv.h>
    <torch/nn/modules/linear.h>
    <torch/serialize.h>)
endif()
# Libraries several stages share, then one folder per stage (stages/).
add_subdirectory(ik)
add_subdirectory(eval)
add_subdirectory(stages)
add_subdirectory(pipeline/engine)
add_subdirectory(pipeline/cli)
if(COMAND_BUILD_TESTS)
  add_subdirectory(tests)
endif()
option(COMAND_BUILD_BENCH "Build the benchmark programs" ON)
if(COMAND_BUILD_BENCH)
  add_subdirectory(bench)
endif()
