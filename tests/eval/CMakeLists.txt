# comand_eval_tests: the metric math (label eval). The reference comparison
# runs ../shared/bench/metrics_ref.py with /usr/bin/python3; the command test
# runs build/comand.
comand_add_test(NAME comand_eval_tests LABEL eval
  SRCS
    fid_test.cc
    legacy_random_test.cc
    metrics_command_test.cc
    metrics_test.cc
    multiaction_test.cc
    protocol_test.cc
    reference_test.cc
  DEPS comand_eval comand_core)
add_dependencies(comand_eval_tests comand)
