# The l2m stage: Latent-to-Motion options (torch-free, header only) and, in
# torch/, the network and the stage body.
add_library(comand_stage_l2m INTERFACE)
target_include_directories(comand_stage_l2m INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(comand_stage_l2m INTERFACE comand_core)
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
