#include "stages/generate/torch/synthesis.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include <glog/logging.h>
#include <torch/types.h>

#include "pipeline/core/error.h"
#include "pipeline/core/frame_rate.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/core/motion/recover.h"
#include "stages/l2m/torch/l2m_stage.h"
#include "stages/matching/latent_matcher.h"
#include "stages/matching/timeline.h"
#include "stages/nn/torch_runtime.h"
#include "stages/t2l/torch/t2l_model.h"

namespace comand::torch_stages {
namespace {

namespace fs = std::filesystem;

constexpr int kMotionDims = 67;
constexpr int64_t kFramesPerLatent = kFramesPerSecond;

RowMatrixXf ToMatrix(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kCPU).to(torch::kFloat32).contiguous();
  RowMatrixXf m(c.size(0), c.size(1));
  std::copy_n(c.data_ptr<float>(), m.size(), m.data());
  return m;
}

torch::Tensor ToTensor(const RowMatrixXf& m) {
  return torch::from_blob(const_cast<float*>(m.data()),
                          {m.rows(), m.cols()},
                          torch::kFloat32)
      .clone();
}

// `run_dir`/`relative`, which must exist (a stage output of the run).
std::string RunPath(const std::string& run_dir, const std::string& relative) {
  const fs::path path = fs::path(run_dir) / relative;
  if (!fs::exists(path)) {
    throw InputError(path.string(),
                     "",
                     "missing: --run must be a `comand run` work directory "
                     "with this stage output (run the pipeline first)");
  }
  return path.string();
}

// The parts of a run that synthesis needs, loaded on `device`.
struct Models {
  stages::MotionStore store;
  L2mModel l2m{nullptr};
  T2lModel t2l{nullptr};
  std::unique_ptr<T2lTextBackend> backend;
  std::unique_ptr<matching::LatentMatcher> matcher;  // with --match only
  torch::Device device = torch::kCPU;
};

Models LoadModels(const SynthesisRequest& request, bool need_t2l) {
  Models m;
  m.device = ParseDevice("--device", request.device);
  m.store =
      stages::ReadMotionStore(RunPath(request.run_dir, "ingest/motions.h5"));
  m.l2m = LoadL2mModel(RunPath(request.run_dir, "l2m"));
  m.l2m->to(m.device);
  if (need_t2l) {
    m.t2l = LoadT2lModel(RunPath(request.run_dir, "t2l"));
    m.t2l->to(m.device);
    m.backend = std::make_unique<T2lTextBackend>(m.t2l->options);
    if (request.match) {
      m.matcher = std::make_unique<matching::LatentMatcher>(
          matching::LatentMatcher::Load(
              RunPath(request.run_dir, "generate/matcher.h5")));
    }
  }
  return m;
}

// The T2L latents [j, 3C] of `text`, matched when the request says so.
RowMatrixXf TextLatents(Models& m,
                        const std::string& text,
                        int64_t j,
                        int threads) {
  stages::StoredCaption caption;
  caption.text = text;  // no tokens: the lower-cased words of the text
  RowMatrixXf latents =
      ToMatrix(PredictLatents(m.t2l, *m.backend, m.backend->Words(caption), j));
  if (m.matcher)
    latents = m.matcher->Gather(m.matcher->Nearest(latents, threads));
  return latents;
}

// J of `seconds`: rounded half up.
int64_t LatentCount(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.5) {
    throw InputError("--seconds",
                     "",
                     "must be at least 0.5 (J = round(seconds) latents, "
                     "J >= 1), got " +
                         std::to_string(seconds));
  }
  const double j = std::floor(seconds + 0.5);
  if (j > matching::kMaxTimelineSeconds) {
    throw InputError("--seconds",
                     "",
                     "at most " +
                         std::to_string(matching::kMaxTimelineSeconds) +
                         " seconds");
  }
  return static_cast<int64_t>(j);
}

// The latents of the timeline SPEC (models.md §6 "Synthesis").
RowMatrixXf TimelineLatents(Models& m,
                            const matching::Timeline& timeline,
                            const SynthesisRequest& request) {
  const std::string latents_path =
      RunPath(request.run_dir, "latents/latents.h5");
  const LatentTable table = ReadLatentTable(latents_path);
  const std::string clusters_path =
      RunPath(request.run_dir, "clusters/clusters.h5");
  std::vector<int32_t> assignment, window_index;
  {
    const Hdf5Reader reader(clusters_path);
    assignment = reader.ReadI32("/assignment");
    window_index =
        reader.ReadI32("/window_index", {int64_t(assignment.size())});
  }
  RowMatrixXf latents(timeline.seconds(), table.dim());
  for (size_t s = 0; s < timeline.segments.size(); ++s) {
    const matching::TimelineSegment& seg = timeline.segments[s];
    const int length = seg.end - seg.start;
    switch (seg.kind) {
      case matching::SlotKind::kBlank:
        for (int t = seg.start; t < seg.end; ++t)
          latents.row(t) = table.blank.transpose();
        break;
      case matching::SlotKind::kCluster: {
        std::vector<int32_t> members;
        for (size_t i = 0; i < assignment.size(); ++i)
          if (assignment[i] == seg.value) members.push_back(window_index[i]);
        if (members.empty()) {
          throw InputError(clusters_path,
                           "/assignment",
                           "cluster " + std::to_string(seg.value) +
                               " has no member windows");
        }
        const int32_t row =
            DrawSegmentMember(members, request.seed, static_cast<int>(s));
        if (row < 0 || row >= table.norm.rows()) {
          throw InputError(
              clusters_path,
              "/window_index",
              "row " + std::to_string(row) + " is not in " + latents_path);
        }
        for (int t = seg.start; t < seg.end; ++t)
          latents.row(t) = table.norm.row(row);
        break;
      }
      case matching::SlotKind::kText:
        latents.middleRows(seg.start, length) =
            TextLatents(m, timeline.texts[seg.value], length, request.threads);
        break;
    }
  }
  return latents;
}

}  // namespace

uint64_t SegmentSeed(uint64_t seed, int segment) {
  // splitmix64 of (seed, segment): distinct streams per segment index.
  uint64_t z =
      seed + 0x9e3779b97f4a7c15ull * (static_cast<uint64_t>(segment) + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

int32_t DrawSegmentMember(const std::vector<int32_t>& members,
                          uint64_t seed,
                          int segment) {
  CHECK(!members.empty());
  std::mt19937_64 rng(SegmentSeed(seed, segment));
  return members[rng() % members.size()];
}

RowMatrixXf LatentsToJoints(L2mModel& model,
                            const RowMatrixXf& latents,
                            int64_t frames,
                            const stages::MotionStore& store,
                            const torch::Device& device,
                            const std::string& source) {
  return MotionFeaturesToJoints(
      ToMatrix(DecodeLatents(model, ToTensor(latents).to(device), frames)),
      store,
      source);
}

RowMatrixXf MotionFeaturesToJoints(const RowMatrixXf& x,
                                   const stages::MotionStore& store,
                                   const std::string& source) {
  CHECK_EQ(x.cols(), kMotionDims);
  RowMatrixXf features = RowMatrixXf::Zero(x.rows(), 263);
  const Eigen::RowVectorXf mean = store.mean.head(kMotionDims).transpose();
  const Eigen::RowVectorXf std_dev = store.std.head(kMotionDims).transpose();
  features.leftCols(kMotionDims) =
      (x.array().rowwise() * std_dev.array()).rowwise() + mean.array();
  return motion::RecoverFromRic(features, source);
}

RowMatrixXf Synthesize(const SynthesisRequest& request) {
  const bool compose = !request.timeline.empty();
  if (!fs::is_directory(request.run_dir)) {
    throw InputError(request.run_dir.empty() ? "--run" : request.run_dir,
                     "--run",
                     "not a directory (a `comand run` work directory)");
  }
  // The cheap checks first: a bad spec or length loads no model.
  int64_t j = 0;
  matching::Timeline timeline;
  if (compose) {
    timeline =
        matching::ParseTimeline(request.timeline,
                                matching::ReadClusterNames(RunPath(
                                    request.run_dir, "clusters/report.json")),
                                "--timeline");
  } else {
    j = LatentCount(request.seconds);
  }
  Models m = LoadModels(request, !compose || !timeline.texts.empty());
  RowMatrixXf latents;
  std::string source;
  if (compose) {
    latents = TimelineLatents(m, timeline, request);
    source = "compose: '" + request.timeline + "'";
  } else {
    latents = TextLatents(m, request.text, j, request.threads);
    source = "generate: \"" + request.text + "\"";
  }
  return LatentsToJoints(m.l2m,
                         latents,
                         kFramesPerLatent * latents.rows(),
                         m.store,
                         m.device,
                         source);
}

}  // namespace comand::torch_stages
