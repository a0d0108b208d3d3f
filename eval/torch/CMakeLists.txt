# comand_eval_torch: the evaluator networks (evaluation.md §3), their weights
# file, `comand embed`, their contrastive training and the action classifier
# of the multi-action scores; linked into the torch plugin. Reuses the torch
# PCH.
comand_add_torch_library(NAME comand_eval_torch
  SRCS
    action_classifier.cc
    evaluator_model.cc
    evaluator_train.cc
  PUBLIC_DEPS
    comand_core
    comand_eval
    comand_text
    comand_nn
    comand_stage_evaluator
)
