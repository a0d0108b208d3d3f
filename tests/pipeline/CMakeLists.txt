add_library(comand_fake_stages STATIC fake_stages.cc)
target_link_libraries(comand_fake_stages PUBLIC comand_pipeline)

add_executable(comand_fake_pipeline fake_pipeline_main.cc)
target_link_libraries(comand_fake_pipeline PRIVATE comand_fake_stages)

comand_add_test(NAME comand_pipeline_tests LABEL pipeline
  SRCS
    command_test.cc
    kill_resume_test.cc
    manifold_test.cc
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
