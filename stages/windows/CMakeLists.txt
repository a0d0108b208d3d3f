# The windows stage: 2 s training and latent windows over the motion store.
comand_add_library(NAME comand_stage_windows
  SRCS
    windows.cc
    windows_options.cc
    windows_stage.cc
  PUBLIC_DEPS
    comand_stage_ingest
    comand_stage_pae
)
