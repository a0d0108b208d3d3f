# comand_torch_tests: the libtorch stages (style.md §12); reuses the torch PCH.
comand_add_test(NAME comand_torch_tests LABEL torch
  SRCS
    dual_stages_test.cc
    l2m_test.cc
    pae_model_test.cc
    pae_train_test.cc
    transformer_blocks_test.cc
  DEPS comand_torch)
# REUSE_FROM needs the PCH owner's flags, -fPIC included (style.md §13);
# the POSITION_INDEPENDENT_CODE property would give an executable -fPIE.
target_compile_options(comand_torch_tests PRIVATE -fPIC)
target_precompile_headers(comand_torch_tests REUSE_FROM comand_torch_pch)

# `comand generate` / `comand compose` end to end on one shared smoke run
# (the binary and its plugin; no libtorch in the test itself).
comand_add_test(NAME comand_synthesis_tests LABEL torch TIMEOUT 900
  SRCS
    synthesis_test.cc
  DEPS comand_core)
add_dependencies(comand_synthesis_tests comand comand_torch_plugin)
