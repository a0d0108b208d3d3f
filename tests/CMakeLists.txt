# The tests mirror the source tree (style.md §2, §12): tests/<path>/<file>_test.cc
# tests <path>/<file>.cc; tests/e2e/ runs the whole graph; tests/testing/ holds
# helpers. One GoogleTest binary per module, each TEST its own ctest entry
# labelled by module (`ctest -L kmeans`).
add_library(comand_testing STATIC testing/test_util.cc)
target_include_directories(comand_testing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(comand_testing PUBLIC GTest::gtest)
target_compile_definitions(comand_testing PRIVATE
  COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COMAND_BINARY_DIR="${PROJECT_BINARY_DIR}")

# Test data made by the tests themselves (a HumanML3D-layout folder).
add_library(comand_testing_data STATIC testing/humanml3d_folder.cc)
target_include_directories(comand_testing_data PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(comand_testing_data PUBLIC comand_synth comand_motion)

# --- pipeline/core and its domain libraries ---------------------------------
comand_add_test(NAME comand_core_tests LABEL core
  SRCS
    pipeline/core/checkpoint_test.cc
    pipeline/core/config_test.cc
    pipeline/core/file_util_test.cc
    pipeline/core/hdf5_io_test.cc
    pipeline/core/npy_io_test.cc
    pipeline/core/options_test.cc
    pipeline/core/progress_test.cc
  DEPS comand_core)

comand_add_test(NAME comand_motion_tests LABEL motion
  SRCS
    pipeline/core/motion/feature_kernel_test.cc
    pipeline/core/motion/features_test.cc
    pipeline/core/motion/gaussian_filter_test.cc
    pipeline/core/motion/mirror_test.cc
    pipeline/core/motion/quaternion_test.cc
    pipeline/core/motion/recover_test.cc
    pipeline/core/motion/rotation_test.cc
    pipeline/core/motion/skeleton_test.cc
    pipeline/core/motion/stats_test.cc
  DEPS comand_motion)

comand_add_test(NAME comand_mocap_tests LABEL mocap
  SRCS
    pipeline/core/mocap/bandai_test.cc
    pipeline/core/mocap/bvh_import_test.cc
    pipeline/core/mocap/bvh_test.cc
    pipeline/core/mocap/bvh_writer_test.cc
    pipeline/core/mocap/fk_test.cc
    pipeline/core/mocap/mapping_test.cc
    pipeline/core/mocap/resample_test.cc
  DEPS comand_mocap)

comand_add_test(NAME comand_text_tests LABEL text
  SRCS
    pipeline/core/text/captions_test.cc
    pipeline/core/text/json_stream_test.cc
    pipeline/core/text/pos_test.cc
    pipeline/core/text/word_vectors_test.cc
  DEPS comand_text)
# The word-vector tests run the converter binary (BinaryDir()/tools).
add_dependencies(comand_text_tests comand_convert_word_vectors)

comand_add_test(NAME comand_synth_tests LABEL synth
  SRCS
    pipeline/core/synth/actions_test.cc
    pipeline/core/synth/body_test.cc
    pipeline/core/synth/captions_test.cc
    pipeline/core/synth/plausibility_test.cc
    pipeline/core/synth/synth_test.cc
  DEPS comand_synth)

# --- libraries -------------------------------------------------------------
comand_add_test(NAME comand_ik_tests LABEL ik
  SRCS
    ik/analytic_ik_test.cc
    ik/bvh_export_test.cc
    ik/ik_costs_test.cc
    ik/ik_options_test.cc
    ik/solver_test.cc
  DEPS comand_ik)

comand_add_test(NAME comand_eval_tests LABEL eval
  SRCS
    eval/fid_test.cc
    eval/legacy_random_test.cc
    eval/metrics_test.cc
    eval/multiaction_test.cc
    eval/protocol_test.cc
    eval/reference_test.cc
  DEPS comand_eval comand_core)

comand_add_test(NAME comand_kmeans_tests LABEL kmeans
  SRCS
    stages/kmeans/kmeans_distances_test.cc
    stages/kmeans/kmeans_test.cc
    stages/kmeans/label_metrics_test.cc
  DEPS comand_kmeans)
# The scalar distance reference must not be contracted to an FMA either
# (stages/kmeans/kmeans_distances.h).
target_compile_options(comand_kmeans_tests PRIVATE -ffp-contract=off)

comand_add_test(NAME comand_tsne_tests LABEL tsne
  SRCS
    stages/tsne/scatter_plot_test.cc
    stages/tsne/stick_figures_test.cc
    stages/tsne/tsne_test.cc
  DEPS comand_tsne)

comand_add_test(NAME comand_matching_tests LABEL matching
  SRCS
    stages/matching/exact_knn_test.cc
    stages/matching/latent_matcher_test.cc
    stages/matching/match_options_test.cc
    stages/matching/timeline_test.cc
  DEPS comand_matching comand_core)

# --- the stages (torch-free parts) ------------------------------------------
comand_add_test(NAME comand_stages_tests LABEL stages
  SRCS
    stages/clusters/cluster_features_test.cc
    stages/clusters/cluster_fit_test.cc
    stages/clusters/cluster_naming_test.cc
    stages/clusters/cluster_outputs_test.cc
    stages/clusters/cluster_quality_test.cc
    stages/clusters/outliers_test.cc
    stages/clusters/pca_test.cc
    stages/evaluate/test_items_test.cc
    stages/ingest/ingest_test.cc
    stages/ingest/splits_test.cc
    stages/report/report_test.cc
    stages/stage_options_test.cc
    stages/windows/windows_test.cc
  DEPS comand_stages comand_engine comand_testing_data)

# --- the engine and the CLI --------------------------------------------------
add_library(comand_fake_stages STATIC pipeline/engine/fake_stages.cc)
target_link_libraries(comand_fake_stages PUBLIC comand_engine)

add_executable(comand_fake_pipeline pipeline/engine/fake_pipeline_main.cc)
target_link_libraries(comand_fake_pipeline PRIVATE comand_fake_stages)

comand_add_test(NAME comand_pipeline_tests LABEL pipeline TIMEOUT 900
  SRCS
    testing/bad_input_files.cc
    e2e/bad_input_test.cc
    e2e/manifold_test.cc
    e2e/memory_limit_test.cc
    e2e/quiet_test.cc
    e2e/smoke_gates_test.cc
    pipeline/cli/command_test.cc
    pipeline/cli/config_command_test.cc
    pipeline/cli/ik_command_test.cc
    pipeline/cli/metrics_command_test.cc
    pipeline/cli/motion_command_test.cc
    pipeline/engine/code_version_test.cc
    pipeline/engine/kill_resume_test.cc
    pipeline/engine/registry_test.cc
    pipeline/engine/runner_test.cc
  DEPS comand_fake_stages comand_stages comand_testing_data comand_ik comand_eval)
add_dependencies(comand_pipeline_tests comand comand_fake_pipeline)
if(TARGET comand_torch_plugin)
  add_dependencies(comand_pipeline_tests comand_torch_plugin)
endif()

# Timing test: its own binary, run alone (RUN_SERIAL), so that parallel
# tests do not share the cores while it measures.
add_executable(comand_startup_tests pipeline/cli/startup_test.cc)
target_link_libraries(comand_startup_tests PRIVATE comand_testing GTest::gtest_main)
target_compile_definitions(comand_startup_tests PRIVATE COMAND_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(comand_startup_tests comand)
gtest_discover_tests(comand_startup_tests PROPERTIES LABELS pipeline RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)

# --- libtorch ---------------------------------------------------------------
if(TARGET comand_torch_plugin)
  # The torch stages' networks and training (style.md §12); reuses the PCH.
  comand_add_test(NAME comand_torch_tests LABEL torch
    SRCS
      stages/l2m/torch/l2m_test.cc
      stages/nn/train_loop_test.cc
      stages/nn/transformer_blocks_test.cc
      stages/pae/torch/pae_model_test.cc
      stages/pae/torch/pae_train_test.cc
      stages/t2l/torch/dual_stages_test.cc
    DEPS comand_torch)
  # REUSE_FROM needs the PCH owner's flags, -fPIC included (style.md §13);
  # the POSITION_INDEPENDENT_CODE property would give an executable -fPIE.
  target_compile_options(comand_torch_tests PRIVATE -fPIC)
  target_precompile_headers(comand_torch_tests REUSE_FROM comand_torch_pch)

  # The evaluator networks, weights file, converter, `comand embed` and
  # training (label eval_torch; `ctest -L torch` matches it).
  comand_add_test(NAME comand_eval_torch_tests LABEL eval_torch TIMEOUT 600
    SRCS
      eval/torch/action_classifier_test.cc
      eval/torch/evaluator_model_test.cc
      eval/torch/evaluator_train_test.cc
    DEPS comand_eval_torch)
  # The round-trip tests run the `comand` binary and its plugin.
  add_dependencies(comand_eval_torch_tests comand comand_torch_plugin)
  target_compile_options(comand_eval_torch_tests PRIVATE -fPIC)
  target_precompile_headers(comand_eval_torch_tests REUSE_FROM comand_torch_pch)
endif()

# --- whole-graph runs (tests/e2e) of the real binary and its plugin ---------
if(TARGET comand_torch_plugin)
  # `comand generate` / `comand compose` end to end on one shared smoke run.
  comand_add_test(NAME comand_synthesis_tests LABEL torch TIMEOUT 900
    SRCS e2e/synthesis_test.cc
    DEPS comand_core)
  add_dependencies(comand_synthesis_tests comand comand_torch_plugin)

  # Determinism of the whole graph (architecture.md §4): micro runs, hence
  # labelled torch (`ctest -R Determinism`; `-LE torch` leaves them out).
  comand_add_test(NAME comand_determinism_tests LABEL torch TIMEOUT 600
    SRCS e2e/determinism_test.cc
    DEPS comand_core comand_text)
  add_dependencies(comand_determinism_tests comand comand_torch_plugin)

  # Kill-and-resume of the whole real graph, a full disk and an unwritable
  # work directory. One CTest entry running the whole binary, so that its
  # tests share one reference run.
  add_executable(comand_graph_kill_resume_tests e2e/graph_kill_resume_test.cc)
  target_link_libraries(comand_graph_kill_resume_tests PRIVATE comand_core comand_testing GTest::gtest_main)
  target_compile_options(comand_graph_kill_resume_tests PRIVATE -Wall -Wextra)
  target_compile_definitions(comand_graph_kill_resume_tests PRIVATE
    COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COMAND_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(comand_graph_kill_resume_tests comand comand_torch_plugin)
  add_test(NAME GraphKillResume COMMAND comand_graph_kill_resume_tests)
  set_tests_properties(GraphKillResume PROPERTIES
    LABELS "pipeline;torch" TIMEOUT 600)
endif()

add_subdirectory(fuzz)
