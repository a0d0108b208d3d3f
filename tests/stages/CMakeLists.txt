comand_add_test(NAME comand_stages_tests LABEL stages
  SRCS
    cluster_naming_test.cc
    ingest_test.cc
    report_test.cc
    splits_test.cc
    test_items_test.cc
    windows_test.cc
  DEPS comand_stages comand_pipeline comand_testing_data)
