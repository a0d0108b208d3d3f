# The t2l stage: Text-to-Latent options and declaration (torch-free) and, in
# torch/, the network and the stage body.
comand_add_library(NAME comand_stage_t2l
  SRCS
    t2l_stage.cc
  PUBLIC_DEPS
    comand_core
    comand_text
)
if(COMAND_WITH_TORCH)
  comand_add_torch_library(NAME comand_stage_t2l_torch
    SRCS
      torch/t2l_model.cc
      torch/t2l_stage.cc
    PUBLIC_DEPS
      comand_stage_t2l
      comand_stage_l2m_torch
      comand_text
      comand_nn
  )
endif()
