comand_add_test(NAME comand_mocap_tests LABEL mocap
  SRCS
    bandai_test.cc
    bvh_import_test.cc
    bvh_test.cc
    bvh_writer_test.cc
    fk_test.cc
    mapping_test.cc
    resample_test.cc
  DEPS comand_mocap)
