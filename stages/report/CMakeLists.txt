# The report stage: Table 3, Table 1 and the multi-action table, and the
# metric gates (configs/gates/).
comand_add_library(NAME comand_stage_report
  SRCS
    gates.cc
    report_options.cc
    report_stage.cc
  PUBLIC_DEPS
    comand_stage_evaluate
)
