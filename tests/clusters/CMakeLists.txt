comand_add_test(NAME comand_clusters_tests LABEL clusters
  SRCS
    kmeans_distances_test.cc
    kmeans_test.cc
    label_metrics_test.cc
  DEPS comand_clusters)
# The scalar distance reference must not be contracted to an FMA either
# (stages/clusters/kmeans_distances.h).
target_compile_options(comand_clusters_tests PRIVATE -ffp-contract=off)
