comand_add_test(NAME comand_motion_tests LABEL motion
  SRCS
    feature_kernel_test.cc
    features_test.cc
    gaussian_filter_test.cc
    mirror_test.cc
    quaternion_test.cc
    recover_test.cc
    rotation_test.cc
    skeleton_test.cc
    stats_test.cc
  DEPS comand_motion)
