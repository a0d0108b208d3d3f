add_library(comand_fake_stages STATIC fake_stages.cc)
target_link_libraries(comand_fake_stages PUBLIC comand_pipeline)

add_executable(comand_fake_pipeline fake_pipeline_main.cc)
target_link_libraries(comand_fake_pipeline PRIVATE comand_fake_stages)

comand_add_test(NAME comand_pipeline_tests LABEL pipeline
  SRCS
    checkpoint_test.cc
    command_test.cc
    kill_resume_test.cc
    motion_command_test.cc
    runner_test.cc
  DEPS comand_fake_stages)
add_dependencies(comand_pipeline_tests comand comand_fake_pipeline)
