# comand_eval_torch_tests: the evaluator networks, weights file, converter,
# `comand embed` and training (label eval_torch; `ctest -L torch` matches it).
comand_add_test(NAME comand_eval_torch_tests LABEL eval_torch TIMEOUT 600
  SRCS
    action_classifier_test.cc
    evaluator_model_test.cc
    evaluator_train_test.cc
  DEPS comand_eval_torch)
# The round-trip tests run the `comand` binary and its plugin.
add_dependencies(comand_eval_torch_tests comand comand_torch_plugin)
# REUSE_FROM needs the PCH owner's flags, -fPIC included (style.md §13).
target_compile_options(comand_eval_torch_tests PRIVATE -fPIC)
target_precompile_headers(comand_eval_torch_tests REUSE_FROM comand_torch_pch)
