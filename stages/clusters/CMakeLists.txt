# comand_clusters: k-means (k-means++ seeding, Hamerly-accelerated Lloyd) and
# label-agreement metrics (models.md §6).
comand_add_library(NAME comand_clusters
  SRCS
    kmeans.cc
    label_metrics.cc
  PUBLIC_DEPS
    comand_core
  PRIVATE_DEPS
    OpenMP::OpenMP_CXX
)
