# The evaluator stage: options and declaration (torch-free) and, in torch/,
# the stage body (the networks and their training are eval/torch/).
comand_add_library(NAME comand_stage_evaluator
  SRCS
    evaluator_stage.cc
  PUBLIC_DEPS
    comand_core
)
if(COMAND_WITH_TORCH)
  comand_add_torch_library(NAME comand_stage_evaluator_torch
    SRCS
      torch/evaluator_stage.cc
    PUBLIC_DEPS
      comand_stage_evaluator
      comand_stage_ingest
      comand_eval_torch
  )
endif()
