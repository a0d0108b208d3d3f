# The evaluator stage: options (torch-free, header only) and, in torch/, the
# stage body (the networks and their training are eval/torch/).
add_library(comand_stage_evaluator INTERFACE)
target_include_directories(comand_stage_evaluator INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(comand_stage_evaluator INTERFACE comand_core)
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
