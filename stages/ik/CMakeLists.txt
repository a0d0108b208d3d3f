# The ik stage: fits the target skeleton to every generated motion (the
# solver is the ik/ library).
comand_add_library(NAME comand_stage_ik
  SRCS
    ik_stage.cc
  PUBLIC_DEPS
    comand_stage_generate
    comand_ik
)
