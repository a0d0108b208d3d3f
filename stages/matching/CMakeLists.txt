# comand_matching: nearest-neighbour matching of latents against the training
# database (FLANN randomized kd-trees or exact brute force) and the timeline
# SPEC of `comand compose` (models.md §5, §6; architecture.md §2).
comand_add_library(NAME comand_matching
  SRCS
    exact_knn.cc
    latent_matcher.cc
    match_options.cc
    timeline.cc
  PUBLIC_DEPS
    comand_core
  PRIVATE_DEPS
    OpenMP::OpenMP_CXX
    lz4
)
# FLANN is used header-only (style.md §13: not through pkg-config); its
# serialisation header includes lz4. Our loops run inside ParallelFor, so
# Eigen must not open nested OpenMP regions of its own in the GEMM.
target_compile_definitions(comand_matching PRIVATE EIGEN_DONT_PARALLELIZE)
