#include "stages/pae/torch/pae_data.h"

#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"

namespace comand::torch_stages {
namespace {

stages::WindowSet ReadSet(const Hdf5Reader& r, const std::string& group) {
  stages::WindowSet s;
  s.motion = r.ReadI32(group + "/motion");
  const int64_t n = static_cast<int64_t>(s.motion.size());
  s.centre = r.ReadI32(group + "/centre", {n});
  s.clamped = r.ReadI32(group + "/clamped", {n});
  return s;
}

}  // namespace

stages::PaeOptions PaeOptionsOf(const RunContext& context) {
  return stages::ReadPaeOptions(context.config->Section("pae"));
}

PaeData LoadPaeData(const RunContext& context,
                    const stages::PaeOptions& options) {
  PaeData d;
  d.store = stages::ReadMotionStore(
      (context.InputDir("ingest") / "motions.h5").string());
  for (const auto& m : d.store.motions) d.features.push_back(&m.features);
  d.channels = stages::PaeInputChannels(options.input);
  const std::string path =
      (context.InputDir("windows") / "windows.h5").string();
  const Hdf5Reader r(path);
  d.window_length = std::stoi(r.ReadAttribute("/", "window_length"));
  if (d.window_length != options.window_length) {
    throw InputError(path,
                     "window_length",
                     "windows were cut with " +
                         std::to_string(d.window_length) +
                         " frames, pae.window_length is " +
                         std::to_string(options.window_length));
  }
  d.train = ReadSet(r, "/train");
  d.latent = ReadSet(r, "/latent");
  for (const auto* set : {&d.train, &d.latent}) {
    for (int32_t m : set->motion) {
      if (m < 0 || m >= static_cast<int32_t>(d.store.motions.size())) {
        throw InputError(path,
                         "motion",
                         "window refers to motion " + std::to_string(m) +
                             " beyond the store");
      }
    }
  }
  return d;
}

torch::Tensor PaeData::Gather(const stages::WindowSet& set,
                              const std::vector<int64_t>& indices,
                              torch::Device device) const {
  std::vector<float> flat = stages::GatherWindows(
      features, store.mean, store.std, set, indices, window_length, channels);
  const int64_t n = static_cast<int64_t>(indices.size());
  torch::Tensor t = torch::from_blob(
      flat.data(),
      {n, static_cast<int64_t>(channels.size()), window_length},
      torch::kFloat32);
  return t.to(device, /*non_blocking=*/false, /*copy=*/true);
}

}  // namespace comand::torch_stages
