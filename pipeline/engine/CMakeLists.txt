# comand_engine: the stage interface (stage.h), the stage table generated
# from stages/CMakeLists.txt (stage_table.h), the registry, the runner with
# its caching, the memory estimates and the on-demand torch plugin loader.
comand_generate_stage_table(STAGES ${COMAND_STAGE_FOLDERS})

comand_add_library(NAME comand_engine
  SRCS
    memory_estimate.cc
    registry.cc
    runner.cc
    torch_loader.cc
    ${COMAND_GENERATED_ENGINE_SRCS}
    ${PROJECT_BINARY_DIR}/generated/torch_plugin_abi.h
  PUBLIC_DEPS
    comand_core
  PRIVATE_DEPS
    comand_stages
    ${CMAKE_DL_LIBS}
)
# torch_plugin_abi.h
target_include_directories(comand_engine PRIVATE ${PROJECT_BINARY_DIR}/generated)

# The plugin that `comand` opens on demand (torch_loader.h): every stage's
# torch target behind one exported table (torch_plugin_api.h), dispatched by
# the generated torch stage table.
if(COMAND_WITH_TORCH)
  add_library(comand_torch_plugin MODULE torch_plugin.cc ${COMAND_GENERATED_PLUGIN_SRCS}
    ${PROJECT_BINARY_DIR}/generated/torch_plugin_abi.h)
  set_target_properties(comand_torch_plugin PROPERTIES
    OUTPUT_NAME comand_torch
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_include_directories(comand_torch_plugin PRIVATE ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(comand_torch_plugin PRIVATE comand_torch comand_eval_torch)
  target_compile_options(comand_torch_plugin PRIVATE -Wall -Wextra)
  target_precompile_headers(comand_torch_plugin REUSE_FROM comand_torch_pch)
endif()
