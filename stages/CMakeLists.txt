# comand_stages: the stages without libtorch (ingest, ...). Torch stages are
# in stages/torch.
comand_add_library(NAME comand_stages
  SRCS
    clusters/cluster_naming.cc
    clusters/clusters_stage.cc
    evaluate/evaluate_options.cc
    evaluate/test_items.cc
    generate/generate_options.cc
    generate/generation_cache.cc
    generate/ik_stage.cc
    ingest/bvh_source.cc
    ingest/humanml3d_source.cc
    ingest/ingest_options.cc
    ingest/ingest_source.cc
    ingest/ingest_stage.cc
    ingest/motion_store.cc
    ingest/splits.cc
    ingest/synthetic_source.cc
    pae/pae_options.cc
    report/gates.cc
    report/report_stage.cc
    report/table3.cc
    windows/windows.cc
    windows/windows_stage.cc
  PUBLIC_DEPS
    comand_core
    comand_clusters
    comand_ik
    comand_matching
    comand_tsne
    comand_motion
    comand_mocap
    comand_synth
    comand_text
  PRIVATE_DEPS
    comand_hdf5
)
