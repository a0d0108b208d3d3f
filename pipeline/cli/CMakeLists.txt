# comand_cli: the subcommands (cli.cc is the table); main.cc -> `comand`.
comand_add_library(NAME comand_cli
  SRCS
    cli.cc
    config_command.cc
    embed_command.cc
    graph_commands.cc
    ik_command.cc
    metrics_command.cc
    motion_commands.cc
    synthesis_commands.cc
    torch_info_command.cc
  PUBLIC_DEPS
    comand_engine
  PRIVATE_DEPS
    CLI11::CLI11
    comand_mocap
    comand_motion
    comand_ik
    comand_eval
)

# The binary does not link libtorch: torch stages live in the plugin
# libcomand_torch.so beside it, opened on demand (pipeline/engine/torch_loader.h).
add_executable(comand main.cc)
target_link_libraries(comand PRIVATE comand_cli)
target_compile_options(comand PRIVATE -Wall -Wextra)
set_target_properties(comand PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(TARGET comand_torch_plugin)
  add_dependencies(comand comand_torch_plugin)
endif()
