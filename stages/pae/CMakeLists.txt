# The pae stage: its options (torch-free) and, in torch/, the Periodic
# Autoencoder, its training and the stage body.
comand_add_library(NAME comand_stage_pae
  SRCS
    pae_options.cc
    pae_stage.cc
  PUBLIC_DEPS
    comand_core
)
if(COMAND_WITH_TORCH)
  comand_add_torch_library(NAME comand_stage_pae_torch
    SRCS
      torch/pae_data.cc
      torch/pae_model.cc
      torch/pae_stage.cc
      torch/pae_train.cc
    PUBLIC_DEPS
      comand_stage_pae
      comand_stage_ingest
      comand_stage_windows
      comand_nn
  )
endif()
