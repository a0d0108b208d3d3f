# comand_eval: the metric math of evaluation.md §5 and the small-data
# protocol of §11.2 (torch-free). The evaluator networks are eval/torch/,
# added by the top-level CMakeLists when the torch stages are built.
#
# FID calls LAPACK/BLAS directly (SYRK, POTRF, TRMM, SYEVD): the project's
# OpenBLAS (OpenMP build, scripts/install-deps.sh), the library numpy uses.
set(BLA_VENDOR OpenBLAS)
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)

comand_add_library(NAME comand_eval
  SRCS
    fid.cc
    legacy_random.cc
    metrics.cc
    multiaction.cc
    protocol.cc
  PUBLIC_DEPS
    comand_core
  PRIVATE_DEPS
    OpenMP::OpenMP_CXX
    LAPACK::LAPACK
    BLAS::BLAS
)

# The evaluator networks (libtorch; linked only into the torch plugin).
if(COMAND_WITH_TORCH)
  add_subdirectory(torch)
endif()
