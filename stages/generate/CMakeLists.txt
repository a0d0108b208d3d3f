# The generate stage: its options and the generation cache (torch-free) and,
# in torch/, the stage body and the synthesis of `comand generate/compose`.
comand_add_library(NAME comand_stage_generate
  SRCS
    generate_options.cc
    generate_stage.cc
    generation_cache.cc
  PUBLIC_DEPS
    comand_core
    comand_matching
  PRIVATE_DEPS
    comand_hdf5
)
if(COMAND_WITH_TORCH)
  comand_add_torch_library(NAME comand_stage_generate_torch
    SRCS
      torch/generate_stage.cc
      torch/synthesis.cc
    PUBLIC_DEPS
      comand_stage_generate
      comand_stage_evaluate
      comand_stage_l2m_torch
      comand_stage_t2l_torch
      comand_motion
  )
endif()
