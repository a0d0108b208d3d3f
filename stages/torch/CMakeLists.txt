# comand_torch: the libtorch stages. Only this folder and eval/torch include
# torch; both reuse one precompiled header.
add_library(comand_torch_pch STATIC ${PROJECT_SOURCE_DIR}/cmake/torch_pch.cc)
target_link_libraries(comand_torch_pch PUBLIC torch OpenMP::OpenMP_CXX)
set_target_properties(comand_torch_pch PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(comand_torch_pch PRIVATE -Wall -Wextra)
target_precompile_headers(comand_torch_pch PRIVATE
  <torch/types.h>
  <torch/nn/module.h>
  <torch/nn/modules/conv.h>
  <torch/nn/modules/linear.h>
  <torch/serialize.h>)

comand_add_library(NAME comand_torch
  SRCS
    generate_stage.cc
    l2m_model.cc
    l2m_stage.cc
    l2m_train.cc
    latents_stage.cc
    pae_data.cc
    pae_model.cc
    pae_stage.cc
    pae_train.cc
    synthesis.cc
    t2l_model.cc
    t2l_stage.cc
    torch_runtime.cc
    transformer_blocks.cc
  PUBLIC_DEPS
    comand_core
    comand_stages
    torch
    OpenMP::OpenMP_CXX
)
target_precompile_headers(comand_torch REUSE_FROM comand_torch_pch)

# The plugin that `comand` opens on demand (pipeline/torch_loader.h).
add_library(comand_torch_plugin MODULE plugin_api.cc)
set_target_properties(comand_torch_plugin PROPERTIES
  OUTPUT_NAME comand_torch
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(comand_torch_plugin PRIVATE comand_torch)
target_link_libraries(comand_torch_plugin PRIVATE comand_eval_torch)
target_compile_options(comand_torch_plugin PRIVATE -Wall -Wextra)
target_precompile_headers(comand_torch_plugin REUSE_FROM comand_torch_pch)
