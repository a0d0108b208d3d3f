comand_add_test(NAME comand_stages_tests LABEL stages
  SRCS
    ingest_test.cc
    splits_test.cc
    windows_test.cc
  DEPS comand_stages comand_pipeline comand_testing_data)
