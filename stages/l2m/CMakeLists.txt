# The l2m stage: Latent-to-Motion options and declaration (torch-free) and,
# in torch/, the network and the stage body.
comand_add_library(NAME comand_stage_l2m
  SRCS
    l2m_stage.cc
  PUBLIC_DEPS
    comand_core
)
if(COMAND_WITH_TORCH)
  comand_add_torch_library(NAME comand_stage_l2m_torch
    SRCS
      torch/l2m_model.cc
      torch/l2m_stage.cc
    PUBLIC_DEPS
      comand_stage_l2m
      comand_stage_ingest
      comand_stage_windows
      comand_nn
  )
endif()
