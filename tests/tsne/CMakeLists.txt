comand_add_test(NAME comand_tsne_tests LABEL tsne
  SRCS
    scatter_plot_test.cc
    tsne_test.cc
  DEPS comand_tsne)
