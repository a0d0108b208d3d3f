#pragma once
// Options of the report stage (config section `report`). Its params are the
// gates file's SHA-256 (report_stage.cc), not these options.

#include <string>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/options.h"

namespace comand::report {

struct ReportOptions {
  std::string gates;  // path of the gates file, "" for none
};
// Reads the `report` section (unknown keys are rejected).
ReportOptions ReadReportOptions(const ConfigNode& node);
// The fields of the `report` section.
const OptionList<ReportOptions>& ReportOptionFields();
std::vector<OptionDoc> ReportOptionDocs();

}  // namespace comand::report
