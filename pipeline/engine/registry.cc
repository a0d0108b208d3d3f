#include "pipeline/engine/registry.h"

#include <algorithm>
#include <set>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/engine/torch_stage.h"
#include "stages/clusters/clusters_stage.h"
#include "stages/evaluate/evaluate_options.h"
#include "stages/evaluator/evaluator_options.h"
#include "stages/generate/generate_options.h"
#include "stages/ik/ik_stage.h"
#include "stages/ingest/ingest_stage.h"
#include "stages/l2m/l2m_options.h"
#include "stages/pae/pae_options.h"
#include "stages/report/report_stage.h"
#include "stages/t2l/t2l_options.h"
#include "stages/windows/windows_stage.h"

namespace comand {

Registry::Registry(std::vector<StageEntry> entries)
    : entries_(std::move(entries)) {
  std::set<std::string> seen;
  for (const auto& e : entries_) {
    for (const auto& in : e.inputs)
      CHECK(seen.count(in)) << e.name << " lists " << in << " before it";
    CHECK(seen.insert(e.name).second) << "duplicate stage " << e.name;
  }
}

const StageEntry* Registry::Find(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::vector<std::string> Registry::Names() const {
  std::vector<std::string> names;
  for (const auto& e : entries_) names.push_back(e.name);
  return names;
}

std::vector<std::string> Registry::Closure(const std::string& source,
                                           const std::string& name) const {
  if (Find(name) == nullptr) {
    std::string known;
    for (const auto& e : entries_)
      known += (known.empty() ? "" : ", ") + e.name;
    throw InputError(
        source, "", "unknown stage '" + name + "' (stages: " + known + ")");
  }
  std::set<std::string> needed = {name};
  // Entries are topologically ordered, so one backward sweep suffices.
  for (auto it = entries_.rbegin(); it != entries_.rend(); ++it) {
    if (needed.count(it->name))
      needed.insert(it->inputs.begin(), it->inputs.end());
  }
  std::vector<std::string> out;
  for (const auto& e : entries_) {
    if (needed.count(e.name)) out.push_back(e.name);
  }
  return out;
}

namespace {

using Factory = std::function<std::unique_ptr<Stage>(const Config&)>;

StageEntry Built(const char* name,
                 std::vector<std::string> inputs,
                 Factory factory) {
  return {name, std::move(inputs), false, "", std::move(factory)};
}

StageEntry Planned(const char* name,
                   std::vector<std::string> inputs,
                   bool torch,
                   const char* issue) {
  return {name, std::move(inputs), torch, issue, nullptr};
}

// The resolved `pae` options: both torch stages of the manifold depend on them.
Json PaeParams(const Config& c) {
  const stages::PaeOptions o = stages::ReadPaeOptions(c.Section("pae"));
  return {{"hidden_channels", o.hidden_channels},
          {"latent_channels", o.latent_channels},
          {"window_length", o.window_length},
          {"window_seconds", o.window_seconds},
          {"batch_size", o.batch_size},
          {"epochs", o.epochs},
          {"steps", o.steps},
          {"lr", o.lr},
          {"lr_min", o.lr_min},
          {"weight_decay", o.weight_decay}};
}

}  // namespace

Registry DefaultRegistry() {
  std::vector<StageEntry> e;
  e.push_back(Built("ingest", {}, stages::MakeIngestStage));
  e.push_back(Built("windows", {"ingest"}, stages::MakeWindowsStage));
  e.push_back(Built("pae", {"ingest", "windows"}, [](const Config& c) {
    return MakeTorchStage(
        "pae", PaeParams(c), stages::kPaeCodeVersion, true, c);
  }));
  e.push_back(
      Built("latents", {"ingest", "windows", "pae"}, [](const Config& c) {
        return MakeTorchStage(
            "latents", PaeParams(c), stages::kLatentsCodeVersion, false, c);
      }));
  e.push_back(
      Built("clusters", {"ingest", "latents"}, clusters::MakeClustersStage));
  e.push_back(Built("l2m", {"ingest", "latents"}, [](const Config& c) {
    return MakeTorchStage("l2m",
                          stages::ReadL2mOptions(c.Section("l2m")).ToJson(),
                          stages::kL2mCodeVersion,
                          true,
                          c);
  }));
  e.push_back(Built("t2l", {"ingest", "latents"}, [](const Config& c) {
    return MakeTorchStage("t2l",
                          stages::ReadT2lOptions(c.Section("t2l")).ToJson(),
                          stages::kT2lCodeVersion,
                          true,
                          c);
  }));
  e.push_back(Built(
      "generate", {"ingest", "latents", "l2m", "t2l"}, [](const Config& c) {
        return MakeTorchStage(
            "generate",
            generate::ReadGenerateOptions(c.Section("generate")).ToJson(),
            generate::kGenerateCodeVersion,
            false,
            c);
      }));
  e.push_back(Built("ik", {"generate"}, generate::MakeIkStage));
  e.push_back(Built("evaluator", {"ingest"}, [](const Config& c) {
    const eval_torch::EvaluatorOptions o =
        eval_torch::ReadEvaluatorOptions(c.Section("evaluator"));
    return MakeTorchStage("evaluator",
                          o.ToJson(),
                          eval_torch::kEvaluatorCodeVersion,
                          o.weights.empty(),
                          c);
  }));
  e.push_back(Built(
      "evaluate",
      {"ingest", "windows", "latents", "clusters", "l2m", "ik", "evaluator"},
      [](const Config& c) {
        return MakeTorchStage(
            "evaluate",
            evaluate::ReadEvaluateOptions(c.Section("evaluate")).ToJson(),
            evaluate::kEvaluateCodeVersion,
            false,
            c);
      }));
  e.push_back(Built("report",
                    {"clusters", "evaluator", "evaluate"},
                    report::MakeReportStage));
  return Registry(std::move(e));
}

}  // namespace comand
