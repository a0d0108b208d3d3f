#include "stages/windows/windows_stage.h"

#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/engine/memory_estimate.h"
#include "stages/ingest/motion_store.h"
#include "stages/pae/pae_options.h"
#include "stages/windows/windows.h"

namespace comand::stages {
namespace {

void WriteSet(Hdf5Writer* w, const std::string& group, const WindowSet& s) {
  w->WriteVector(group + "/motion", s.motion);
  w->WriteVector(group + "/centre", s.centre);
  w->WriteVector(group + "/clamped", s.clamped);
}

class WindowsStage : public Stage {
 public:
  explicit WindowsStage(const Config& config)
      : options_(ReadWindowsOptions(config)) {}
  const char* Name() const override { return "windows"; }
  std::string CodeVersion() const override { return "1"; }
  Json Params() const override {
    return {{"train_stride", options_.train_stride},
            {"window_length", options_.window_length}};
  }
  // The store it reads (memory::WindowsBytes of its frame count).
  int64_t EstimateMemoryBytes(const RunContext& ctx) const override {
    return memory::WindowsBytes(
        memory::StoreFrames((ctx.InputDir("ingest") / "motions.h5").string()));
  }

  StageReport Run(const RunContext& ctx) override {
    const std::string store_path =
        (ctx.InputDir("ingest") / "motions.h5").string();
    const MotionStore store = ReadMotionStore(store_path);
    WindowSet train, latent;
    for (size_t m = 0; m < store.motions.size(); ++m) {
      const MotionRecord& r = store.motions[m];
      const int64_t n = r.features.rows();
      if (n < 1) throw InputError(store_path, r.name, "motion has no frames");
      if (r.split == Split::kTrain)
        AddTrainWindows(static_cast<int32_t>(m),
                        n,
                        options_.train_stride,
                        options_.window_length,
                        &train);
      AddLatentWindows(
          static_cast<int32_t>(m), n, options_.window_length, &latent);
    }
    Hdf5Writer w((ctx.stage_dir / "windows.h5").string());
    WriteSet(&w, "/train", train);
    WriteSet(&w, "/latent", latent);
    w.SetAttribute(
        "/", "window_length", std::to_string(options_.window_length));
    w.SetAttribute("/", "train_stride", std::to_string(options_.train_stride));
    w.Commit();
    StageReport report;
    report.outputs = {"windows.h5"};
    report.num_items = train.size() + latent.size();
    int64_t clamped = 0;
    for (int32_t c : latent.clamped) clamped += c > 0;
    report.summary = {{"train_windows", train.size()},
                      {"latent_windows", latent.size()},
                      {"latent_windows_clamped", clamped},
                      {"motions", store.motions.size()}};
    return report;
  }

 private:
  WindowsOptions options_;
};

}  // namespace

void WindowsOptions::Check(const ConfigNode& windows) const {
  CheckGt(windows, "train_stride", train_stride, 0);
}

WindowsOptions ReadWindowsOptions(const Config& config) {
  const ConfigNode windows = config.Section("windows");
  WindowsOptions o;
  windows.Read("train_stride", &o.train_stride);
  windows.RejectUnknownKeys({"train_stride"});
  o.Check(windows);
  // The window length is the PAE's: read (and checked) with its options.
  o.window_length =
      static_cast<int>(ReadPaeOptions(config.Section("pae")).window_length);
  return o;
}

std::unique_ptr<Stage> MakeWindowsStage(const Config& config) {
  return std::make_unique<WindowsStage>(config);
}

}  // namespace comand::stages
