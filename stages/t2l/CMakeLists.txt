# The t2l stage: Text-to-Latent options (torch-free, header only) and, in
# torch/, the network and the stage body.
add_library(comand_stage_t2l INTERFACE)
target_include_directories(comand_stage_t2l INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(comand_stage_t2l INTERFACE comand_core)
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
