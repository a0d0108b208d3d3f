# The ingest stage: HumanML3D folders, BVH mocap and synthetic motion into
# one motion store (motion_store.h documents its layout).
comand_add_library(NAME comand_stage_ingest
  SRCS
    bvh_source.cc
    humanml3d_source.cc
    ingest_options.cc
    ingest_source.cc
    ingest_stage.cc
    motion_store.cc
    splits.cc
    synthetic_source.cc
  PUBLIC_DEPS
    comand_core
    comand_motion
    comand_mocap
    comand_synth
    comand_text
  PRIVATE_DEPS
    comand_hdf5
)
