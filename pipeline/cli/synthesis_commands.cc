// `comand generate` and `comand compose` (architecture.md §2): text or a
// timeline of actions → latents → one L2M decode → one motion, from the
// models of a `comand run` work directory. The torch part runs in the plugin
// (pipeline/engine/torch_loader.h, stages/generate/torch/synthesis.h); the IK
// and the writing happen here. Outputs: .npy joint positions (T, 22, 3) f32, T
// = 20·J; with --features the 263-d rows of the IK fit (T − 1, 263) f32; .bvh
// the fitted motion on the target skeleton. Every output is written atomically
// and only after all inputs were read, so an error writes nothing.
//
// Seeds: a cluster segment of a timeline draws its member latent with
// std::mt19937_64 seeded from (--seed, the segment's index in time order),
// stages/generate/torch/synthesis.h SegmentSeed; text and blank segments use no
// randomness, so generate's output does not depend on --seed.

#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <glog/logging.h>

#include "ik/bvh_export.h"
#include "ik/ik_options.h"
#include "ik/solver.h"
#include "pipeline/cli/commands.h"
#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/frame_rate.h"
#include "pipeline/core/logging.h"
#include "pipeline/core/npy_io.h"
#include "pipeline/engine/torch_loader.h"

namespace comand {
namespace {

struct SynthesisArgs {
  SynthesisRequest request;
  std::string out;
  bool features = false;
  std::string ik = "ceres";
};

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void RunSynthesis(const std::string& command, const SynthesisArgs& a) {
  const std::string source = "comand " + command;
  const bool bvh = EndsWith(a.out, ".bvh");
  if (!bvh && !EndsWith(a.out, ".npy")) {
    throw InputError(
        source, "--out", "expected a .npy or .bvh path, got '" + a.out + "'");
  }
  if (bvh && a.features) {
    throw InputError(
        source, "--features", "applies to .npy output only, not .bvh");
  }
  CheckOneOf(source, "--ik", a.ik, {"ceres", "analytic"});
  if (!std::filesystem::is_directory(a.request.run_dir)) {
    throw InputError(a.request.run_dir,
                     "--run",
                     "not a directory: expected the work directory of a "
                     "`comand run`");
  }
  if (command == "generate" && !(a.request.seconds >= 0.5)) {
    throw InputError(source,
                     "--seconds",
                     "must be at least 0.5 (J = round(seconds) latents, "
                     "J >= 1), got " +
                         std::to_string(a.request.seconds));
  }

  const TorchPluginApi& api = LoadTorchPlugin();
  const std::string problem =
      api.configure(a.request.threads, a.request.device, GetVerbosity());
  if (!problem.empty()) throw InputError("--device", "", problem);
  const RowMatrixXf joints = api.synthesize(a.request);  // [T, 66]
  const int64_t frames = joints.rows();

  if (!bvh && !a.features) {
    WriteNpyF32(a.out, {frames, 22, 3}, joints.data());
  } else {
    ik::IkOptions options = ik::ReadIkOptions(ConfigNode::Detached(source));
    options.method = a.ik;
    const ik::IkFit fit = ik::FitMotion(joints.cast<double>(), options, source);
    if (bvh) {
      ik::WriteFitBvh(a.out, fit.motion);
    } else {
      WriteNpyF32(a.out,
                  {fit.features.rows(), fit.features.cols()},
                  fit.features.data());
    }
  }
  LOG(INFO) << command << ": " << frames / kFramesPerSecond << " s, " << frames
            << " frames -> " << a.out;
}

// The options both commands share.
void AddCommonOptions(CLI::App* sub, SynthesisArgs* a) {
  sub->add_option("--run",
                  a->request.run_dir,
                  "Work directory of a `comand run` (ingest, latents, "
                  "clusters, l2m, t2l, generate)")
      ->required();
  sub->add_option("--out",
                  a->out,
                  "Output: .npy joint positions (T,22,3) float32 "
                  "(T = 20 x seconds), or .bvh (the motion on the target "
                  "skeleton, through the IK)")
      ->required();
  sub->add_flag("--features",
                a->features,
                "With .npy: write the 263-d features (T-1,263) of the IK fit "
                "instead of the joints");
  sub->add_flag("--match",
                a->request.match,
                "Nearest-neighbour matching of the T2L latents against the "
                "training latents (generate/matcher.h5)");
  sub->add_option("--ik",
                  a->ik,
                  "IK method for .bvh / --features: ceres | "
                  "analytic");
  sub->add_option("--threads",
                  a->request.threads,
                  "libtorch intra-op threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--device", a->request.device, "cpu, cuda or cuda:N");
}

}  // namespace

void AddSynthesisCommands(CLI::App* app) {
  auto g = std::make_shared<SynthesisArgs>();
  CLI::App* generate =
      app->add_subcommand("generate", "Text -> motion (.npy or .bvh)");
  AddCommonOptions(generate, g.get());
  generate->add_option("--text", g->request.text, "The text prompt")
      ->required();
  generate
      ->add_option("--seconds",
                   g->request.seconds,
                   "Length: J = round(seconds) latents (half up), 20 frames "
                   "each; at least 0.5")
      ->required();
  generate->add_option("--seed",
                       g->request.seed,
                       "Seed (generate draws nothing; kept for "
                       "symmetry with compose)");
  generate->callback([g] { RunSynthesis("generate", *g); });

  auto c = std::make_shared<SynthesisArgs>();
  CLI::App* compose = app->add_subcommand(
      "compose", "A timeline of actions -> one motion (.npy or .bvh)");
  AddCommonOptions(compose, c.get());
  compose
      ->add_option("--timeline",
                   c->request.timeline,
                   "ACTION@START-END,... with ACTION a cluster name, "
                   "cluster:ID, blank or \"free text\"; seconds")
      ->required();
  compose->add_option("--seed",
                      c->request.seed,
                      "Seed of the cluster member draws (default 0)");
  compose->callback([c] { RunSynthesis("compose", *c); });
}

}  // namespace comand
