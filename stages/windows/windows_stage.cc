#include "stages/windows/windows_stage.h"

#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/engine/memory_estimate.h"
#include "stages/ingest/motion_store.h"
#include "stages/windows/windows.h"
#include "stages/windows/windows_options.h"

namespace comand::stages {
namespace {

void WriteSet(Hdf5Writer* w, const std::string& group, const WindowSet& s) {
  w->WriteVector(group + "/motion", s.motion);
  w->WriteVector(group + "/centre", s.centre);
  w->WriteVector(group + "/clamped", s.clamped);
}

StageReport RunWindows(const RunContext& ctx) {
  const WindowsOptions options = ReadWindowsOptions(*ctx.config);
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
                      options.train_stride,
                      options.window_length,
                      &train);
    AddLatentWindows(
        static_cast<int32_t>(m), n, options.window_length, &latent);
  }
  Hdf5Writer w((ctx.stage_dir / "windows.h5").string());
  WriteSet(&w, "/train", train);
  WriteSet(&w, "/latent", latent);
  w.SetAttribute("/", "window_length", std::to_string(options.window_length));
  w.SetAttribute("/", "train_stride", std::to_string(options.train_stride));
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

}  // namespace
}  // namespace comand::stages

namespace comand::stage::windows {

namespace {

Json Params(const Config& c) { return stages::ReadWindowsOptions(c).ToJson(); }

// The store it reads (memory::WindowsBytes of its frame count).
int64_t Memory(const RunContext& ctx) {
  return memory::WindowsBytes(
      memory::StoreFrames((ctx.InputDir("ingest") / "motions.h5").string()));
}

}  // namespace

StageSpec Spec() {
  return {"windows",
          {"ingest"},
          Params,
          Memory,
          nullptr,
          stages::WindowsOptionDocs};
}

StageReport Run(const RunContext& ctx) { return stages::RunWindows(ctx); }

}  // namespace comand::stage::windows
