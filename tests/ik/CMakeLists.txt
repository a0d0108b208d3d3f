comand_add_test(NAME comand_ik_tests LABEL ik
  SRCS
    analytic_ik_test.cc
    bvh_export_test.cc
    ik_command_test.cc
    ik_costs_test.cc
    ik_options_test.cc
    solver_test.cc
  DEPS comand_ik)
