comand_add_test(NAME comand_clusters_tests LABEL clusters
  SRCS
    kmeans_test.cc
    label_metrics_test.cc
  DEPS comand_clusters)
