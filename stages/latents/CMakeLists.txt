# The latents stage: A, F, B (and P) of every latent window, from the trained
# PAE (torch only; its options are the pae section).
comand_add_library(NAME comand_stage_latents
  SRCS
    latents_stage.cc
  PUBLIC_DEPS
    comand_stage_pae
)
if(COMAND_WITH_TORCH)
  comand_add_torch_library(NAME comand_stage_latents_torch
    SRCS
      torch/latents_stage.cc
    PUBLIC_DEPS
      comand_stage_latents
      comand_stage_pae_torch
  )
endif()
