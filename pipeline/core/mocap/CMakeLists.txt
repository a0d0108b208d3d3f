# comand_mocap: BVH parsing, forward kinematics, joint mapping to the 22
# HumanML3D joints, resampling, and BVH export (SKELETON.md in the Bandai data).
comand_add_library(NAME comand_mocap
  SRCS
    bvh.cc
    bvh_import.cc
    bvh_writer.cc
    fk.cc
    mapping.cc
    resample.cc
  PUBLIC_DEPS
    comand_core
    comand_motion
)
