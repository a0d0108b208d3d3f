#include "stages/report/gates.h"

#include <cmath>
#include <cstdio>

#include <yaml-cpp/yaml.h>

#include "pipeline/core/error.h"

namespace comand::report {
namespace {

std::string Number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

}  // namespace

std::string DefaultGateFile(const std::string& stage) {
  if (stage == "evaluate") return "metrics.json";
  if (stage == "evaluator" || stage == "pae" || stage == "l2m" ||
      stage == "t2l")
    return "train.json";
  return "report.json";
}

std::vector<Gate> ReadGates(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", std::string("cannot read gates: ") + e.what());
  }
  if (!root.IsSequence())
    throw InputError(path, "", "a gates file is a YAML list of gates");
  std::vector<Gate> gates;
  for (size_t i = 0; i < root.size(); ++i) {
    const YAML::Node& n = root[i];
    const std::string record = "gate " + std::to_string(i + 1) + " (line " +
                               std::to_string(n.Mark().line + 1) + ")";
    if (!n.IsMap()) throw InputError(path, record, "is not a mapping");
    Gate g;
    try {
      for (const auto& kv : n) {
        const std::string key = kv.first.as<std::string>();
        if (key == "name") {
          g.name = kv.second.as<std::string>();
        } else if (key == "metric") {
          const std::string metric = kv.second.as<std::string>();
          const size_t slash = metric.find('/');
          if (slash == std::string::npos || slash == 0 ||
              slash + 1 == metric.size())
            throw InputError(
                path, record, "metric '" + metric + "' is not STAGE/POINTER");
          g.stage = metric.substr(0, slash);
          g.pointer = metric.substr(slash);
        } else if (key == "file") {
          g.file = kv.second.as<std::string>();
        } else if (key == "min") {
          g.min = kv.second.as<double>();
        } else if (key == "max") {
          g.max = kv.second.as<double>();
        } else {
          throw InputError(path,
                           record,
                           "unknown key '" + key +
                               "' (allowed: name, metric, file, min, max)");
        }
      }
    } catch (const YAML::Exception& e) {
      throw InputError(path, record, std::string("bad value: ") + e.what());
    }
    if (g.stage.empty()) throw InputError(path, record, "has no metric");
    if (!g.min && !g.max)
      throw InputError(path, record, "needs min or max (or both)");
    if (g.min && g.max && *g.min > *g.max)
      throw InputError(path, record, "min is above max");
    if (g.name.empty()) g.name = g.stage + g.pointer;
    if (g.file.empty()) g.file = DefaultGateFile(g.stage);
    gates.push_back(g);
  }
  return gates;
}

GateResult CheckGate(const Gate& gate, const Json& report) {
  GateResult r;
  r.gate = gate;
  const std::string what =
      gate.name + " (" + gate.stage + "/" + gate.file + gate.pointer + ")";
  Json::json_pointer pointer;
  try {
    pointer = Json::json_pointer(gate.pointer);
  } catch (const Json::exception& e) {
    r.message = what + ": bad pointer: " + e.what();
    return r;
  }
  if (!report.contains(pointer) || !report.at(pointer).is_number()) {
    r.message = what + ": no such number in the report";
    return r;
  }
  r.value = report.at(pointer).get<double>();
  if (!std::isfinite(r.value)) {
    r.message = what + " = " + Number(r.value) + " is not finite";
    return r;
  }
  if (gate.min && r.value < *gate.min) {
    r.message = what + " = " + Number(r.value) + " is below the floor " +
                Number(*gate.min);
    return r;
  }
  if (gate.max && r.value > *gate.max) {
    r.message = what + " = " + Number(r.value) + " is above the ceiling " +
                Number(*gate.max);
    return r;
  }
  r.passed = true;
  r.message = what + " = " + Number(r.value) + " ok";
  return r;
}

Json GateResultJson(const GateResult& r) {
  Json j = {{"name", r.gate.name},
            {"metric", r.gate.stage + "/" + r.gate.file + r.gate.pointer},
            {"value", r.value},
            {"passed", r.passed},
            {"message", r.message}};
  if (r.gate.min) j["min"] = *r.gate.min;
  if (r.gate.max) j["max"] = *r.gate.max;
  return j;
}

}  // namespace comand::report
