# The clusters stage: k-means on the latents, cluster names from captions,
# label files and Table 1, t-SNE picture, label agreement and the feature
# ablation.
comand_add_library(NAME comand_stage_clusters
  SRCS
    cluster_features.cc
    cluster_files.cc
    cluster_fit.cc
    cluster_naming.cc
    cluster_outputs.cc
    cluster_quality.cc
    cluster_report.cc
    clusters_options.cc
    clusters_stage.cc
    outliers.cc
    pca.cc
  PUBLIC_DEPS
    comand_stage_ingest
    comand_stage_pae
    comand_stage_windows
    comand_kmeans
    comand_tsne
    comand_ik
)
