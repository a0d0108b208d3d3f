#include "stages/ik/ik_stage.h"

#include <algorithm>

#include <glog/logging.h>

#include "ik/ik_options.h"
#include "ik/solver.h"
#include "pipeline/core/error.h"
#include "pipeline/core/logging.h"
#include "pipeline/engine/memory_estimate.h"
#include "stages/generate/generation_cache.h"

namespace comand::generate {
namespace {

StageReport RunIk(const RunContext& ctx) {
  const ik::IkOptions options = ik::ReadIkOptions(ctx.config->Section("ik"));
  const std::string in = (ctx.InputDir("generate") / "cache.h5").string();
  const GenerationCache joints = ReadGenerationCache(in);
  if (joints.width != 66)
    throw InputError(in, "/", "expected joints (width 66)");
  GenerationCache out;
  out.width = 263;
  Json report = Json::object();
  StageReport stage;
  for (const auto& [name, variant] : joints.variants) {
    std::vector<RowMatrixXd> motions;
    std::vector<std::string> sources;
    for (size_t k = 0; k < variant.keys.size(); ++k) {
      motions.push_back(variant.rows[k].cast<double>());
      sources.push_back(in + ": " + name + " \"" + variant.keys[k].caption +
                        "\" length " + std::to_string(variant.keys[k].length));
    }
    Progress progress("ik " + name, static_cast<int64_t>(motions.size()));
    const std::vector<ik::IkFit> fits =
        ik::FitMotions(motions, options, ctx.num_threads, sources);
    progress.Update(static_cast<int64_t>(fits.size()));
    progress.Finish();
    CacheVariant features;
    double sum = 0, worst = 0, iterations = 0;
    int unconverged = 0;
    for (size_t k = 0; k < fits.size(); ++k) {
      features.Add(variant.keys[k], fits[k].features);
      sum += fits[k].mpjpe;
      worst = std::max(worst, fits[k].mpjpe);
      iterations += fits[k].iterations;
      unconverged += fits[k].converged ? 0 : 1;
    }
    const double n = std::max<double>(1.0, fits.size());
    report[name] = {{"motions", fits.size()},
                    {"mpjpe_mm_mean", 1000.0 * sum / n},
                    {"mpjpe_mm_max", 1000.0 * worst},
                    {"iterations_mean", iterations / n},
                    {"unconverged", unconverged}};
    stage.num_items += static_cast<int64_t>(fits.size());
    out.variants[name] = std::move(features);
  }
  WriteGenerationCache((ctx.stage_dir / "cache.h5").string(), out);
  WriteJson((ctx.stage_dir / "report.json").string(), report);
  stage.outputs = {"cache.h5", "report.json"};
  stage.summary = report;
  return stage;
}

}  // namespace
}  // namespace comand::generate

namespace comand::stage::ik {

namespace {

Json Params(const Config& c) {
  return ::comand::ik::ReadIkOptions(c.Section("ik")).ToJson();
}

int64_t Memory(const RunContext& ctx) {
  return memory::IkBytes(
      memory::FileBytes((ctx.InputDir("generate") / "cache.h5").string()));
}

}  // namespace

StageSpec Spec() {
  return {
      "ik", {"generate"}, Params, Memory, nullptr, ::comand::ik::IkOptionDocs};
}

StageReport Run(const RunContext& ctx) { return generate::RunIk(ctx); }

}  // namespace comand::stage::ik
