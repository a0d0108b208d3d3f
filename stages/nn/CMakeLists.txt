# comand_nn: what the torch stages share: transformer blocks, the torch
# runtime (threads, devices) and the one training loop.
comand_add_torch_library(NAME comand_nn
  SRCS
    torch_runtime.cc
    train_loop.cc
    transformer_blocks.cc
  PUBLIC_DEPS
    comand_core
)
