# The evaluate stage: options, test items and the tables it writes
# (torch-free) and, in torch/, the stage body and the multi-action scores.
comand_add_library(NAME comand_stage_evaluate
  SRCS
    evaluate_options.cc
    evaluate_stage.cc
    multiaction_table.cc
    table3.cc
    test_items.cc
  PUBLIC_DEPS
    comand_stage_ingest
)
if(COMAND_WITH_TORCH)
  comand_add_torch_library(NAME comand_stage_evaluate_torch
    SRCS
      torch/evaluate_stage.cc
      torch/multiaction_eval.cc
    PUBLIC_DEPS
      comand_stage_evaluate
      comand_stage_evaluator
      comand_stage_generate_torch
      comand_eval_torch
  )
endif()
