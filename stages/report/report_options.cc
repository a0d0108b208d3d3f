#include "stages/report/report_options.h"

namespace comand::report {

ReportOptions ReadReportOptions(const ConfigNode& n) {
  ReportOptions o;
  n.Read("gates", &o.gates);
  n.RejectUnknownKeys({"gates"});
  return o;
}

}  // namespace comand::report
