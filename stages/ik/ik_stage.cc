#include "stages/ik/ik_stage.h"

#include <algorithm>

#include <glog/logging.h>

#include "ik/ik_options.h"
#include "ik/solver.h"
#include "pipeline/core/error.h"
#include "pipeline/core/logging.h"
#include "stages/generate/generation_cache.h"

namespace comand::generate {
namespace {

class IkStage : public Stage {
 public:
  explicit IkStage(const Config& config)
      : options_(ik::ReadIkOptions(config.Section("ik"))),
        threads_(config.global().threads) {}
  const char* Name() const override { return "ik"; }
  std::string CodeVersion() const override { return "1"; }
  Json Params() const override {
    return {{"method", options_.method},
            {"position_weight", options_.position_weight},
            {"rotation_smoothness_weight", options_.rotation_smoothness_weight},
            {"root_smoothness_weight", options_.root_smoothness_weight},
            {"twist_weight", options_.twist_weight},
            {"loss", options_.loss},
            {"loss_scale", options_.loss_scale},
            {"max_iterations", options_.max_iterations},
            {"function_tolerance", options_.function_tolerance},
            {"gradient_tolerance", options_.gradient_tolerance},
            {"parameter_tolerance", options_.parameter_tolerance},
            {"linear_solver", options_.linear_solver},
            {"foot_threshold", options_.foot_threshold}};
  }
  StageReport Run(const RunContext& ctx) override;

 private:
  ik::IkOptions options_;
  int threads_;
};

StageReport IkStage::Run(const RunContext& ctx) {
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
        ik::FitMotions(motions, options_, ctx.num_threads, sources);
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

std::unique_ptr<Stage> MakeIkStage(const Config& config) {
  return std::make_unique<IkStage>(config);
}

}  // namespace comand::generate
