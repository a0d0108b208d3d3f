#pragma once
// Options of the report stage (config section `report`).

#include <string>

#include "pipeline/core/config.h"

namespace comand::report {

struct ReportOptions {
  std::string gates;  // path of the gates file, "" for none
};
// Reads the `report` section (unknown keys are rejected).
ReportOptions ReadReportOptions(const ConfigNode& node);

}  // namespace comand::report
