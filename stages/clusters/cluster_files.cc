#include "stages/clusters/cluster_files.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "ik/analytic_ik.h"
#include "ik/bvh_export.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/motion/skeleton.h"
#include "pipeline/core/npy_io.h"
#include "stages/ingest/motion_store.h"
#include "stages/tsne/scatter_plot.h"
#include "stages/tsne/stick_figures.h"
#include "stages/tsne/tsne.h"

namespace comand::clusters {
namespace {

constexpr int kSamplesPerCluster = 3;
constexpr int kPosesPerPicture = 5;

// Cluster c's members (indices into w.rows) by squared distance to its
// centroid, nearest first; members with inlier[i] == 0 left out.
std::vector<std::pair<float, int64_t>> NearestMembers(
    const ClusteredWindows& w,
    const KMeansResult& km,
    int c,
    const std::vector<uint8_t>& inlier) {
  std::vector<std::pair<float, int64_t>> members;
  for (size_t i = 0; i < w.rows->size(); ++i) {
    if (km.assignment[i] != c || (!inlier.empty() && !inlier[i])) continue;
    members.push_back(
        {(w.x->row(i) - km.centroids.row(c)).squaredNorm(), int64_t(i)});
  }
  std::sort(members.begin(), members.end());
  return members;
}

// The store's joints [Tw, 66] around the centre of latent row `row`, edge
// frames repeated.
RowMatrixXf WindowJoints(const ClusteredWindows& w, int64_t row) {
  const int tw = w.window_length;
  const RowMatrixXf& joints = w.store->motions[w.latents->motion[row]].joints;
  RowMatrixXf window(tw, 66);
  for (int t = 0; t < tw; ++t) {
    const int64_t frame = std::clamp<int64_t>(
        w.latents->centre[row] - tw / 2 + t, 0, joints.rows() - 1);
    window.row(t) = joints.row(frame);
  }
  return window;
}

// The HumanML3D bones, left side blue, right side red, the spine grey.
std::vector<tsne::Bone> SkeletonBones() {
  std::vector<tsne::Bone> bones;
  for (int j = 1; j < motion::kNumJoints; ++j) {
    const std::string name = motion::kJointNames[j];
    const unsigned rgb = name.rfind("left", 0) == 0    ? 0x1f77b4
                         : name.rfind("right", 0) == 0 ? 0xd62728
                                                       : 0x404040;
    bones.push_back({motion::kParents[j], j, rgb});
  }
  return bones;
}

}  // namespace

void WriteSamples(const RunContext& ctx,
                  const ClusteredWindows& w,
                  const KMeansResult& km,
                  const std::vector<ClusterName>& names,
                  StageReport* report) {
  const std::filesystem::path dir = ctx.stage_dir / "samples";
  std::filesystem::create_directories(dir);
  Json index = Json::array();
  for (int c = 0; c < static_cast<int>(km.centroids.rows()); ++c) {
    const auto members = NearestMembers(w, km, c, {});
    for (int s = 0;
         s < kSamplesPerCluster && s < static_cast<int>(members.size());
         ++s) {
      const int64_t row = (*w.rows)[members[s].second];
      const RowMatrixXf window = WindowJoints(w, row);
      char file[64];
      std::snprintf(file, sizeof(file), "cluster_%02d_%d.npy", c, s);
      WriteNpyF32(
          (dir / file).string(), {w.window_length, 22, 3}, window.data());
      report->outputs.push_back(std::string("samples/") + file);
      std::string bvh = file;
      bvh.replace(bvh.size() - 4, 4, ".bvh");
      ik::WriteFitBvh((dir / bvh).string(),
                      ik::AnalyticIk(window.cast<double>()));
      report->outputs.push_back("samples/" + bvh);
      index.push_back(
          {{"file", std::string("samples/") + file},
           {"bvh", "samples/" + bvh},
           {"cluster", c},
           {"name", names[c].name},
           {"motion", w.store->motions[w.latents->motion[row]].name},
           {"centre", w.latents->centre[row]}});
    }
  }
  WriteJson((dir / "index.json").string(), index);
  report->outputs.push_back("samples/index.json");
}

std::vector<std::string> WritePictures(const RunContext& ctx,
                                       const ClusteredWindows& w,
                                       const KMeansResult& km,
                                       const std::vector<uint8_t>& inlier,
                                       const std::vector<ClusterName>& names,
                                       StageReport* report) {
  // The folder holds this run's pictures only (a run with a larger k left
  // more).
  const std::filesystem::path dir = ctx.stage_dir / "pictures";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::vector<tsne::Bone> bones = SkeletonBones();
  std::vector<std::string> paths(km.centroids.rows());
  for (int c = 0; c < static_cast<int>(km.centroids.rows()); ++c) {
    const auto members = NearestMembers(w, km, c, inlier);
    if (members.empty()) continue;
    const int64_t row = (*w.rows)[members[0].second];
    const RowMatrixXf window = WindowJoints(w, row);
    std::vector<RowMatrixXf> poses;
    for (int p = 0; p < kPosesPerPicture; ++p) {
      const int t = p * (w.window_length - 1) / (kPosesPerPicture - 1);
      RowMatrixXf pose(motion::kNumJoints, 2);
      for (int j = 0; j < motion::kNumJoints; ++j)
        pose.row(j) << window(t, 3 * j), window(t, 3 * j + 1);  // X, Y
      poses.push_back(pose);
    }
    char file[64];
    std::snprintf(file, sizeof(file), "cluster_%02d.png", c);
    const std::string caption = std::to_string(c) + " " + names[c].name + ": " +
                                w.store->motions[w.latents->motion[row]].name +
                                " @" + std::to_string(w.latents->centre[row]);
    tsne::WriteStickFiguresPng((dir / file).string(), poses, bones, caption);
    paths[c] = std::string("pictures/") + file;
    report->outputs.push_back(paths[c]);
  }
  return paths;
}

RowMatrixXf WriteTsne(const RunContext& ctx,
                      const ClustersOptions& options,
                      uint64_t seed,
                      int threads,
                      const ClusteredWindows& w,
                      const KMeansResult& km,
                      const std::vector<ClusterName>& names,
                      const std::vector<int32_t>& content,
                      StageReport* report) {
  const int64_t n = w.x->rows();
  tsne::TsneOptions t;
  t.perplexity = std::min(options.perplexity, (n - 1) / 3.0);
  t.iterations = options.tsne_iterations;
  t.seed = seed;
  t.threads = threads;
  const RowMatrixXf xy = tsne::Tsne(*w.x, t);
  std::vector<int> group(km.assignment.begin(), km.assignment.end());
  std::vector<std::string> legend;
  for (int c = 0; c < options.kmeans.k; ++c)
    legend.push_back(std::to_string(c) + " " + names[c].name);
  tsne::WriteScatterPng((ctx.stage_dir / "tsne.png").string(),
                        xy,
                        group,
                        legend,
                        "t-SNE of " + options.features +
                            " latents, coloured by cluster (k = " +
                            std::to_string(options.kmeans.k) + ")");
  report->outputs.push_back("tsne.png");
  if (!w.store->content_names.empty()) {
    std::vector<int> label_group(content.begin(), content.end());
    tsne::WriteScatterPng(
        (ctx.stage_dir / "tsne_labels.png").string(),
        xy,
        label_group,
        w.store->content_names,
        "t-SNE of " + options.features + " latents, coloured by content label");
    report->outputs.push_back("tsne_labels.png");
  }
  return xy;
}

void WriteClustersH5(const RunContext& ctx,
                     const ClusteredWindows& w,
                     const KMeansResult& km,
                     const RowMatrixXf& xy) {
  Hdf5Writer h5((ctx.stage_dir / "clusters.h5").string());
  h5.WriteVector("/assignment", km.assignment);
  h5.WriteMatrix("/features", *w.x);
  h5.WriteMatrix("/centroids", km.centroids);
  std::vector<int32_t> window_index(w.rows->begin(), w.rows->end());
  h5.WriteVector("/window_index", window_index);
  h5.WriteMatrix("/tsne", xy);
  h5.Commit();
}

}  // namespace comand::clusters
