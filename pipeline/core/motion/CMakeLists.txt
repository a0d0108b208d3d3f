# comand_motion: the HumanML3D motion representation (humanml3d-format.md).
comand_add_library(NAME comand_motion
  SRCS
    features.cc
    gaussian_filter.cc
    mirror.cc
    quaternion.cc
    recover.cc
    rotation.cc
    skeleton.cc
    stats.cc
  PUBLIC_DEPS
    comand_core
)
# Reference term order must survive: no FMA contraction (also if -march
# enables FMA). sqrt without the errno branch gives the same IEEE results.
target_compile_options(comand_motion PRIVATE -ffp-contract=off -fno-math-errno)
