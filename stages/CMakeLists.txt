# The stages, one folder each (named as `comand status` prints them), and the
# libraries several of them share (style.md §2). A stage folder holds its
# options, its body and, when it needs libtorch, a torch/ part: a second
# target that only the plugin links (pipeline/engine/torch_plugin.cc).
#
# Shared libraries: k-means, t-SNE, nearest-neighbour matching, and (torch)
# the transformer blocks, torch runtime and training loop in nn/.
add_subdirectory(kmeans)
add_subdirectory(tsne)
add_subdirectory(matching)
if(COMAND_WITH_TORCH)
  add_subdirectory(nn)
endif()

# THE list of stages, in graph order (inputs before their users). The stage
# table, the plugin dispatch and the code versions are generated from it
# (pipeline/engine/stage_table.h): adding a stage is its folder plus its
# name here.
set(COMAND_STAGE_FOLDERS
  ingest windows pae latents clusters l2m t2l generate ik evaluator evaluate report)
set(COMAND_STAGE_FOLDERS ${COMAND_STAGE_FOLDERS} PARENT_SCOPE)
foreach(stage ${COMAND_STAGE_FOLDERS})
  add_subdirectory(${stage})
endforeach()

# comand_stages: every stage's torch-free target (the engine's registry,
# status and config validation); comand_torch: every stage's torch target.
add_library(comand_stages INTERFACE)
add_library(comand_torch INTERFACE)
foreach(stage ${COMAND_STAGE_FOLDERS})
  if(TARGET comand_stage_${stage})
    target_link_libraries(comand_stages INTERFACE comand_stage_${stage})
  endif()
  if(TARGET comand_stage_${stage}_torch)
    target_link_libraries(comand_torch INTERFACE comand_stage_${stage}_torch)
  endif()
endforeach()
