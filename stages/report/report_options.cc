#include "stages/report/report_options.h"

namespace comand::report {

const OptionList<ReportOptions>& ReportOptionFields() {
  using O = ReportOptions;
  static const OptionList<O> list = OptionList<O>().Add(COMAND_OPTION(
      O,
      gates,
      "metric gates file (the run fails when one fails); \"\": none"));
  return list;
}

std::vector<OptionDoc> ReportOptionDocs() {
  return ReportOptionFields().Docs("report");
}

ReportOptions ReadReportOptions(const ConfigNode& n) {
  return ReportOptionFields().Read(n);
}

}  // namespace comand::report
