#include "pipeline/engine/registry.h"

#include <algorithm>
#include <set>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/logging.h"
#include "pipeline/core/parallel.h"
#include "pipeline/engine/memory_estimate.h"
#include "pipeline/engine/stage_table.h"
#include "pipeline/engine/torch_loader.h"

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

class SpecStage : public Stage {
 public:
  SpecStage(const StageTableRow& row, const Config& config)
      : spec_(row.spec),
        torch_(row.torch),
        run_(row.run),
        params_(spec_.params(config)),
        checkpoints_(spec_.checkpoints != nullptr &&
                     spec_.checkpoints(config)) {
    if (torch_) {
      params_["threads"] = EffectiveThreads(config.global().threads);
      params_["device"] = config.global().device;
    }
  }
  const char* Name() const override { return spec_.name; }
  Json Params() const override { return params_; }
  std::string CodeVersion() const override {
    return StageCodeVersion(spec_.name);
  }
  bool UsesCheckpoints() const override { return checkpoints_; }
  // The stage's own estimate, plus what mapping libtorch adds to the process
  // when the first torch stage of a run loads the plugin.
  int64_t EstimateMemoryBytes(const RunContext& ctx) const override {
    const int64_t runtime =
        torch_ && !TorchLoaded() ? memory::kTorchRuntimeBytes : 0;
    return runtime + spec_.memory(ctx);
  }
  StageReport Run(const RunContext& ctx) override {
    if (!torch_) return run_(ctx);
    const TorchPluginApi& api = LoadTorchPlugin();
    const std::string problem =
        api.configure(ctx.num_threads, ctx.device, GetVerbosity());
    if (!problem.empty()) throw InputError(ctx.config_path, "device", problem);
    return api.run_stage(spec_.name, ctx);
  }

 private:
  StageSpec spec_;
  bool torch_;
  StageReport (*run_)(const RunContext&);  // torch-free stages only
  Json params_;
  bool checkpoints_;
};

}  // namespace

std::unique_ptr<Stage> MakeSpecStage(const StageTableRow& row,
                                     const Config& config) {
  return std::make_unique<SpecStage>(row, config);
}

Registry RegistryFromTable(const std::vector<StageTableRow>& table) {
  std::vector<StageEntry> entries;
  for (const StageTableRow& row : table) {
    const StageSpec& spec = row.spec;
    CHECK(spec.params != nullptr) << spec.name << ": StageSpec has no params";
    CHECK(spec.memory != nullptr)
        << spec.name << ": StageSpec has no memory estimate";
    CHECK(spec.docs != nullptr)
        << spec.name << ": StageSpec has no option docs";
    CHECK(row.torch || row.run != nullptr) << spec.name << ": no Run()";
    entries.push_back(
        {spec.name, spec.inputs, row.torch, [row](const Config& config) {
           return MakeSpecStage(row, config);
         }});
  }
  return Registry(std::move(entries));
}

Registry DefaultRegistry() { return RegistryFromTable(StageTable()); }

}  // namespace comand
