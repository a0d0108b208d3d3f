#include "pipeline/engine/torch_stage.h"

#include "pipeline/core/error.h"
#include "pipeline/core/parallel.h"
#include "pipeline/engine/torch_loader.h"

namespace comand {
namespace {

class TorchStage : public Stage {
 public:
  TorchStage(std::string name,
             Json params,
             std::string code_version,
             bool checkpoints)
      : name_(std::move(name)),
        params_(std::move(params)),
        code_version_(std::move(code_version)),
        checkpoints_(checkpoints) {}
  const char* Name() const override { return name_.c_str(); }
  Json Params() const override { return params_; }
  std::string CodeVersion() const override { return code_version_; }
  bool UsesCheckpoints() const override { return checkpoints_; }
  StageReport Run(const RunContext& ctx) override {
    const TorchPluginApi& api = LoadTorchPlugin();
    const std::string problem = api.configure(ctx.num_threads, ctx.device);
    if (!problem.empty()) throw InputError(ctx.config_path, "device", problem);
    return api.run_stage(name_, ctx);
  }

 private:
  std::string name_;
  Json params_;
  std::string code_version_;
  bool checkpoints_;
};

}  // namespace

std::unique_ptr<Stage> MakeTorchStage(const std::string& name,
                                      Json params,
                                      std::string code_version,
                                      bool uses_checkpoints,
                                      const Config& config) {
  params["threads"] = EffectiveThreads(config.global().threads);
  params["device"] = config.global().device;
  return std::make_unique<TorchStage>(
      name, std::move(params), std::move(code_version), uses_checkpoints);
}

}  // namespace comand
