#include "pipeline/engine/memory_estimate.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "pipeline/engine/stage.h"
#include "pipeline/engine/torch_loader.h"
#include "stages/evaluate/evaluate_options.h"
#include "stages/pae/pae_options.h"

namespace comand {
namespace {
namespace fs = std::filesystem;

int64_t FileBytes(const fs::path& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  return ec ? 0 : static_cast<int64_t>(size);
}

// Upper bound on the evaluation's test items: the captions of the test
// motions (each item carries at least one caption), from two small i32
// datasets of the store instead of the whole store.
int64_t TestCaptions(const std::string& motions_h5) {
  try {
    const Hdf5Reader r(motions_h5);
    const std::vector<int32_t> split = r.ReadI32("/motions/split");
    const std::vector<int32_t> motion = r.ReadI32("/captions/motion");
    return std::count_if(motion.begin(), motion.end(), [&](int32_t m) {
      return m >= 0 && m < static_cast<int32_t>(split.size()) && split[m] == 2;
    });
  } catch (const InputError&) {
    return 0;
  }
}

// A "Key:   1234 kB" line of /proc/self/status, in bytes; -1 when absent.
int64_t ProcStatusBytes(const std::string& key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.compare(0, key.size() + 1, key + ":") != 0) continue;
    try {
      return std::stoll(line.substr(key.size() + 1)) * 1024;
    } catch (const std::exception&) {
      return -1;
    }
  }
  return -1;
}

}  // namespace

bool ResetPeakRss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5" << std::flush;
  return static_cast<bool>(out);
}

int64_t PeakRssBytes() { return ProcStatusBytes("VmHWM"); }
int64_t CurrentRssBytes() { return ProcStatusBytes("VmRSS"); }

int64_t EstimateTorchStageBytes(const std::string& stage,
                                const RunContext& ctx) {
  static const std::set<std::string> kTorchStages = {
      "pae", "latents", "l2m", "t2l", "generate", "evaluator", "evaluate"};
  if (!kTorchStages.count(stage)) return 0;
  // The first torch stage of a process maps libtorch.
  const int64_t runtime = TorchLoaded() ? 0 : memory::kTorchRuntimeBytes;
  if (ctx.config == nullptr) return runtime;
  const std::string store = (ctx.InputDir("ingest") / "motions.h5").string();
  const int64_t frames = memory::StoreFrames(store);
  if (frames == 0) return runtime;
  if (stage == "pae" || stage == "latents") {
    const stages::PaeOptions pae =
        stages::ReadPaeOptions(ctx.config->Section("pae"));
    const int64_t batch =
        stage == "pae" ? std::max<int64_t>(pae.batch_size, 256) : 256;
    return runtime + memory::PaeBytes(frames, batch, pae.window_length);
  }
  if (stage == "evaluate") {
    const evaluate::EvaluateOptions options =
        evaluate::ReadEvaluateOptions(ctx.config->Section("evaluate"));
    const int64_t files = FileBytes(ctx.InputDir("ik") / "cache.h5") +
                          FileBytes(ctx.InputDir("evaluator") / "weights.h5");
    return runtime +
           memory::EvaluateBytes(frames,
                                 files,
                                 TestCaptions(store) * options.crops_per_item,
                                 options.batch_size);
  }
  return runtime;  // l2m, t2l, generate, evaluator: only the runtime known
}

}  // namespace comand
