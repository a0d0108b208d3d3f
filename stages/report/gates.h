#pragma once
// clang-format off
// Metric gates for continuous evaluation: a YAML list kept in the repository
// (configs/gates/), each entry a metric of this run with a floor or a
// ceiling. `report` checks them after every run and fails the run, naming
// the metric, the gate and the value, when one does not hold.
//
// File format:
//   - name: real_r_precision_top3      # what the message calls it
//     metric: evaluate/real/r_precision/2
//     min: 0.5                         # floor (inclusive); and/or
//     max: 1.0                         # ceiling (inclusive)
// `metric` is STAGE/JSON-POINTER: the first component names a stage's
// report (evaluate → evaluate/metrics.json, evaluator →
// evaluator/train.json, clusters → clusters/report.json, or any
// STAGE/FILE.json given as `file:`), the rest is a JSON pointer inside it.
// clang-format on

#include <optional>
#include <string>
#include <vector>

#include "pipeline/core/json_io.h"

namespace comand::report {

struct Gate {
  std::string name;
  std::string stage;    // first component of `metric`
  std::string pointer;  // the rest, as a JSON pointer ("/real/fid")
  std::string file;     // the JSON file inside the stage folder
  std::optional<double> min, max;
};

// Reads a gates file. Throws InputError naming `path`, the entry and the
// problem (unknown key, no metric, neither min nor max, min > max).
std::vector<Gate> ReadGates(const std::string& path);

// The report file a stage's gates read by default ("metrics.json" for
// evaluate, "train.json" for evaluator and pae, "report.json" otherwise).
std::string DefaultGateFile(const std::string& stage);

struct GateResult {
  Gate gate;
  double value = 0.0;
  bool passed = false;
  std::string message;  // "real_r_precision_top3: ... = 0.31 < floor 0.5"
};

// Checks one gate against the parsed report of its stage. A missing value
// or a non-number fails the gate with a message saying so.
GateResult CheckGate(const Gate& gate, const Json& report);

Json GateResultJson(const GateResult& result);

}  // namespace comand::report
