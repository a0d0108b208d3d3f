# comand_synth: the built-in synthetic motion source (architecture.md §5).
comand_add_library(NAME comand_synth
  SRCS
    body.cc
    captions.cc
    gait.cc
    gestures.cc
    jumps.cc
    locomotion.cc
    plausibility.cc
    synth.cc
    turn.cc
    whole_body.cc
  PUBLIC_DEPS
    comand_core
    comand_motion
  PRIVATE_DEPS
    OpenMP::OpenMP_CXX
)

# Writes one clip per action as .npy joint positions for tools/render_motion.py.
add_executable(comand_synth_dump ${PROJECT_SOURCE_DIR}/tools/synth_dump.cc)
target_link_libraries(comand_synth_dump PRIVATE comand_synth)
target_compile_options(comand_synth_dump PRIVATE -Wall -Wextra)
set_target_properties(comand_synth_dump PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
