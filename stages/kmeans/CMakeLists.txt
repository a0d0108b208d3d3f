# comand_kmeans: k-means (k-means++ seeding, Hamerly-accelerated Lloyd) and
# label-agreement metrics (models.md §6).
comand_add_library(NAME comand_kmeans
  SRCS
    kmeans.cc
    kmeans_distances.cc
    label_metrics.cc
  PUBLIC_DEPS
    comand_core
  PRIVATE_DEPS
    OpenMP::OpenMP_CXX
)
# Distances are a multiply and an add, never contracted to an FMA, so the
# kernels' clones and the scalar reference give the same bits (kmeans_distances.h).
target_compile_options(comand_kmeans PRIVATE -ffp-contract=off)
