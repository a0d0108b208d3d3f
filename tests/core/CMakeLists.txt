comand_add_test(NAME comand_core_tests LABEL core
  SRCS
    npy_io_test.cc
  DEPS comand_core)
