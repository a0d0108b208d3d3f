# comand_pipeline: the stage engine (stage.h, registry, runner, checkpoints),
# the on-demand torch loader and the subcommands; main.cc -> `comand`.
comand_add_library(NAME comand_pipeline
  SRCS
    memory_estimate.cc
    registry.cc
    runner.cc
    torch_loader.cc
    torch_stage.cc
  PUBLIC_DEPS
    comand_core
  PRIVATE_DEPS
    comand_stages
    ${CMAKE_DL_LIBS}
)

comand_add_library(NAME comand_commands
  SRCS
    commands/cli.cc
    commands/embed_command.cc
    commands/graph_commands.cc
    commands/ik_command.cc
    commands/metrics_command.cc
    commands/motion_commands.cc
    commands/pending_commands.cc
    commands/synthesis_commands.cc
    commands/torch_info_command.cc
  PUBLIC_DEPS
    comand_pipeline
  PRIVATE_DEPS
    CLI11::CLI11
    comand_mocap
    comand_motion
    comand_ik
    comand_eval
)

# The binary does not link libtorch: torch stages live in the plugin
# libcomand_torch.so beside it, opened on demand (torch_loader.h).
add_executable(comand main.cc)
target_link_libraries(comand PRIVATE comand_commands)
target_compile_options(comand PRIVATE -Wall -Wextra)
set_target_properties(comand PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(TARGET comand_torch_plugin)
  add_dependencies(comand comand_torch_plugin)
endif()
