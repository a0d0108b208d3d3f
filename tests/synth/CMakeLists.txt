comand_add_test(NAME comand_synth_tests LABEL synth
  SRCS
    actions_test.cc
    body_test.cc
    captions_test.cc
    plausibility_test.cc
    synth_test.cc
  DEPS
    comand_synth
)
