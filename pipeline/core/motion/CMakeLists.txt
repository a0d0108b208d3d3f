# comand_motion: the HumanML3D motion representation (humanml3d-format.md).
comand_add_library(NAME comand_motion
  SRCS
    skeleton.cc
  PUBLIC_DEPS
    comand_core
)
