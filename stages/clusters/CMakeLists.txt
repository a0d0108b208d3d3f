# The clusters stage: k-means on the latents, cluster names from captions,
# t-SNE picture, label agreement and the feature ablation.
comand_add_library(NAME comand_stage_clusters
  SRCS
    cluster_naming.cc
    clusters_options.cc
    clusters_stage.cc
  PUBLIC_DEPS
    comand_stage_ingest
    comand_stage_pae
    comand_stage_windows
    comand_kmeans
    comand_tsne
    comand_ik
)
