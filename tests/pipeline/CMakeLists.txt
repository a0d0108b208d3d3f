add_library(comand_fake_stages STATIC fake_stages.cc)
target_link_libraries(comand_fake_stages PUBLIC comand_pipeline)

add_executable(comand_fake_pipeline fake_pipeline_main.cc)
target_link_libraries(comand_fake_pipeline PRIVATE comand_fake_stages)

comand_add_test(NAME comand_pipeline_tests LABEL pipeline
  SRCS
    ../testing/bad_input_files.cc
    bad_input_test.cc
    command_test.cc
    kill_resume_test.cc
    manifold_test.cc
    memory_limit_test.cc
    motion_command_test.cc
    runner_test.cc
    smoke_gates_test.cc
  DEPS comand_fake_stages comand_stages comand_testing_data)
add_dependencies(comand_pipeline_tests comand comand_fake_pipeline)
if(TARGET comand_torch_plugin)
  add_dependencies(comand_pipeline_tests comand_torch_plugin)
endif()

# Timing test: its own binary, run alone (RUN_SERIAL), so that parallel
# tests do not share the cores while it measures.
add_executable(comand_startup_tests startup_test.cc)
target_link_libraries(comand_startup_tests PRIVATE comand_testing GTest::gtest_main)
target_compile_definitions(comand_startup_tests PRIVATE COMAND_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(comand_startup_tests comand)
gtest_discover_tests(comand_startup_tests PROPERTIES LABELS pipeline RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)

# Determinism of the whole graph (architecture.md §4): micro runs of the
# real binary with its libtorch plugin, hence labelled torch like
# tests/torch's synthesis tests (`ctest -R Determinism`; `-LE torch` leaves
# them out).
if(TARGET comand_torch_plugin)
  add_executable(comand_determinism_tests determinism_test.cc)
  target_link_libraries(comand_determinism_tests PRIVATE comand_core comand_text comand_testing GTest::gtest_main)
  target_compile_options(comand_determinism_tests PRIVATE -Wall -Wextra)
  target_compile_definitions(comand_determinism_tests PRIVATE
    COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COMAND_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(comand_determinism_tests comand comand_torch_plugin)
  gtest_discover_tests(comand_determinism_tests
    PROPERTIES LABELS torch TIMEOUT 600
    DISCOVERY_TIMEOUT 60)
endif()

# Kill-and-resume of the whole real graph, a full disk and an unwritable
# work directory (the binary and its torch plugin on a micro config). One
# CTest entry running the whole binary, so that its tests share one
# reference run.
if(TARGET comand_torch_plugin)
  add_executable(comand_graph_kill_resume_tests graph_kill_resume_test.cc)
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
