comand_add_test(NAME comand_core_tests LABEL core
  SRCS
    checkpoint_test.cc
    config_test.cc
    file_util_test.cc
    hdf5_io_test.cc
    npy_io_test.cc
    progress_test.cc
  DEPS comand_core)
