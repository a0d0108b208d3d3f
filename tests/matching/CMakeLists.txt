comand_add_test(NAME comand_matching_tests LABEL matching
  SRCS
    exact_knn_test.cc
    latent_matcher_test.cc
    match_options_test.cc
    timeline_test.cc
  DEPS comand_matching comand_core)
