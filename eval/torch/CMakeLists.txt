# comand_eval_torch: the evaluator networks (evaluation.md §3), their weights
# file, `comand embed` and the `evaluator` training stage; linked into the
# torch plugin by stages/torch. Reuses the torch PCH.
comand_add_library(NAME comand_eval_torch
  SRCS
    action_classifier.cc
    evaluate_stage.cc
    evaluator_model.cc
    evaluator_stage.cc
    evaluator_train.cc
    multiaction_eval.cc
  PUBLIC_DEPS
    comand_core
    comand_eval
    comand_text
    comand_stages
    comand_matching
    comand_torch
    torch
)
target_precompile_headers(comand_eval_torch REUSE_FROM comand_torch_pch)
