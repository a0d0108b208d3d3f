// The manifold stages (windows -> pae -> latents) end to end through the
// `comand` binary, which opens the torch plugin.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "pipeline/core/file_util.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/npy_io.h"
#include "stages/ingest/motion_store.h"
#include "stages/windows/windows.h"
#include "tests/testing/humanml3d_folder.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {
namespace fs = std::filesystem;

std::string Smoke() { return testing::SourceDir() + "/configs/smoke.yaml"; }

std::string Args(const std::string& config,
                 const std::string& work,
                 const std::vector<std::string>& sets) {
  std::string a =
      "-q run " + config + " --workdir " + work + " --until latents";
  for (const auto& s : sets) a += " --set " + s;
  return a;
}

const std::vector<std::string> kSmall = {
    "ingest.synthetic.num_motions=72", "pae.steps=80", "threads=2"};

TEST(Manifold, SmokeRunsToLatentsAndReusesEverything) {
  const std::string work = testing::TestDir();
  const auto first = testing::RunComand(Args(Smoke(), work, kSmall));
  ASSERT_EQ(first.status, 0) << first.output;
  const stages::MotionStore store =
      stages::ReadMotionStore(work + "/ingest/motions.h5");
  Hdf5Reader r(work + "/latents/latents.h5");
  const RowMatrixXf afb = r.ReadMatrixF32("/afb", 12);  // smoke: C = 4
  const RowMatrixXf norm = r.ReadMatrixF32("/afb_norm", 12);
  const auto offset = r.ReadI64("/motion_offset");
  const auto motion = r.ReadI32("/window_motion");
  ASSERT_EQ(offset.size(), store.motions.size() + 1);
  int64_t expected = 0;
  for (size_t m = 0; m < store.motions.size(); ++m) {
    EXPECT_EQ(offset[m + 1] - offset[m],
              stages::NumLatents(store.motions[m].features.rows()));
    for (int64_t i = offset[m]; i < offset[m + 1]; ++i)
      EXPECT_EQ(motion[i], static_cast<int32_t>(m));
    expected += stages::NumLatents(store.motions[m].features.rows());
  }
  EXPECT_EQ(afb.rows(), expected);
  // F lies in the FFT band [1/window, floor(Tw/2)/window] = [0.5, 10] Hz.
  EXPECT_GE(afb.middleCols(4, 4).minCoeff(), 0.5f - 1e-5f);
  EXPECT_LE(afb.middleCols(4, 4).maxCoeff(), 10.f + 1e-5f);
  // The training latents normalise to zero mean, unit std.
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(12),
                  sq = Eigen::VectorXd::Zero(12);
  int64_t n = 0;
  for (int64_t i = 0; i < norm.rows(); ++i) {
    if (store.motions[motion[i]].split != stages::Split::kTrain) continue;
    sum += norm.row(i).transpose().cast<double>();
    sq += norm.row(i).transpose().cast<double>().array().square().matrix();
    ++n;
  }
  for (int d = 0; d < 12; ++d) {
    EXPECT_NEAR(sum[d] / n, 0.0, 1e-4);
    EXPECT_NEAR(sq[d] / n, 1.0, 1e-3);
  }
  const Json train = ReadJson(work + "/pae/train.json");
  ASSERT_FALSE(train["epochs"].empty());
  EXPECT_LT(train["epochs"].back()["train_loss"].get<double>(),
            train["epochs"][0]["train_loss"].get<double>());
  EXPECT_GT(train["val_joint_error_mm"].get<double>(), 0.0);

  const auto second = testing::RunComand(
      "run " + Smoke() + " --workdir " + work + " --until latents --set " +
      kSmall[0] + " --set " + kSmall[1] + " --set " + kSmall[2]);
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_NE(second.output.find("0 stages ran, 4 reused"), std::string::npos)
      << second.output;
}

TEST(Manifold, KilledTrainingResumesToIdenticalModelAndLatents) {
  const std::string dir = testing::TestDir();
  const std::vector<std::string> sets = {
      "ingest.synthetic.num_motions=36", "pae.steps=400", "threads=2"};
  ASSERT_EQ(testing::RunComand(Args(Smoke(), dir + "/clean", sets)).status, 0);
  const Json expected = {
      ReadJson(dir + "/clean/pae/stage.json")["outputs"],
      ReadJson(dir + "/clean/latents/stage.json")["outputs"]};
  const std::string exe = testing::BinaryDir() + "/comand";
  std::vector<std::string> argv = {exe,
                                   "-q",
                                   "run",
                                   Smoke(),
                                   "--workdir",
                                   dir + "/killed",
                                   "--until",
                                   "latents"};
  for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});
  // One kill at a random point, then kills right after the first and the
  // second checkpoint of the training: each rerun resumes from there.
  std::mt19937 rng(3);
  testing::RunProcess(argv, std::uniform_int_distribution<int>(100, 600)(rng));
  const std::string state = dir + "/killed/pae/checkpoints/state.json";
  int resumed = 0;
  int64_t last_step =
      -1;  // each kill waits for a checkpoint newer than the last one
  for (int k = 0; k < 2; ++k) {
    const bool killed = testing::RunProcessKilledWhen(argv, [&] {
      if (!fs::exists(state)) return false;
      try {
        const Json j = ReadJson(state);
        if (!j.contains("step") || j["step"].get<int64_t>() <= last_step)
          return false;
        last_step = j["step"].get<int64_t>();
        return true;
      } catch (const std::exception&) {
        return false;  // state.json is replaced atomically; a read can still
                       // race a rename
      }
    });
    resumed += killed;
  }
  ASSERT_TRUE(testing::RunProcess(argv));
  EXPECT_EQ(resumed, 2) << "the kills did not land inside training";
  const Json got = {ReadJson(dir + "/killed/pae/stage.json")["outputs"],
                    ReadJson(dir + "/killed/latents/stage.json")["outputs"]};
  EXPECT_EQ(got, expected);
}

TEST(Manifold, HumanMl3dFolderRunsToLatentsWithTinySizes) {
  const std::string dir = testing::TestDir();
  testing::WriteHumanMl3dFolder(dir + "/HumanML3D");
  const std::string config = testing::SourceDir() + "/configs/humanml3d.yaml";
  const auto r = testing::RunComand(Args(config,
                                         dir + "/work",
                                         {"ingest.root=" + dir + "/HumanML3D",
                                          "windows.train_stride=5",
                                          "pae.hidden_channels=4",
                                          "pae.latent_channels=2",
                                          "pae.epochs=2"}));
  ASSERT_EQ(r.status, 0) << r.output;
  Hdf5Reader latents(dir + "/work/latents/latents.h5");
  EXPECT_EQ(latents.Shape("/afb")[1], 6);
  EXPECT_EQ(ReadJson(dir + "/work/pae/train.json")["epochs"].size(), 2u);
}

// The PAE's dominant channel on walking tracks the walking rhythm. The
// generator's step_frequency counts foot contacts (one step = one contact);
// joint positions repeat once per gait cycle (a left and a right step), so
// the PAE's frequency is the cycle frequency f_step / 2 (see docs/data.md).
TEST(Manifold, WalkingFrequencyFollowsTheGaitCycle) {
  const std::string work = testing::TestDir();
  const auto r = testing::RunComand(Args(Smoke(),
                                         work,
                                         {"ingest.synthetic.actions=[walk]",
                                          "ingest.synthetic.num_motions=60",
                                          "pae.steps=1200",
                                          "pae.hidden_channels=22",
                                          "pae.latent_channels=8"}));
  ASSERT_EQ(r.status, 0) << r.output;
  const stages::MotionStore store =
      stages::ReadMotionStore(work + "/ingest/motions.h5");
  Hdf5Reader latents(work + "/latents/latents.h5");
  const RowMatrixXf afb = latents.ReadMatrixF32("/afb", 24);
  const auto motion = latents.ReadI32("/window_motion");
  const auto clamped = latents.ReadI32("/window_clamped");
  std::vector<int64_t> rows;  // whole windows inside a clip
  for (int64_t i = 0; i < afb.rows(); ++i) {
    if (clamped[i] == 0) rows.push_back(i);
  }
  ASSERT_GT(rows.size(), 50u);
  Eigen::VectorXd amplitude = Eigen::VectorXd::Zero(8);
  for (int64_t i : rows)
    amplitude += afb.row(i).head(8).transpose().cast<double>();
  Eigen::Index channel = 0;
  amplitude.maxCoeff(&channel);
  int cycle_hits = 0, step_hits = 0;
  for (int64_t i : rows) {
    const double f = afb(i, 8 + channel),
                 f_step = store.motions[motion[i]].step_frequency;
    cycle_hits += std::abs(f - f_step / 2) <= 0.5;
    step_hits += std::abs(f - f_step) <= 0.5;
  }
  const double cycle = double(cycle_hits) / rows.size(),
               step = double(step_hits) / rows.size();
  RecordProperty("within_half_hz_of_cycle", std::to_string(cycle));
  RecordProperty("within_half_hz_of_step", std::to_string(step));
  std::printf(
      "dominant channel %d: |F - f_step/2| <= 0.5 Hz on %.0f%%, |F - f_step| "
      "<= 0.5 Hz on %.0f%% of %zu windows\n",
      static_cast<int>(channel),
      100 * cycle,
      100 * step,
      rows.size());
  EXPECT_GE(cycle, 0.8);
}

TEST(Clusters, SmokeReportTableAndPictures) {
  const std::string work = testing::TestDir();
  const auto r =
      testing::RunComand("-q run " + Smoke() + " --workdir " + work +
                         " --until clusters --set "
                         "ingest.synthetic.num_motions=72 --set pae.steps=150");
  ASSERT_EQ(r.status, 0) << r.output;
  const Json j = ReadJson(work + "/clusters/report.json");
  EXPECT_EQ(j["k"], 12);
  ASSERT_EQ(j["clusters"].size(), 12u);
  int64_t total = 0;
  std::set<std::string> names;
  for (const Json& c : j["clusters"]) {
    total += c["size"].get<int64_t>();
    EXPECT_TRUE(names.insert(c["name"].get<std::string>()).second)
        << "duplicate name " << c["name"];
    EXPECT_LE(c["top_words"].size(), 5u);
  }
  EXPECT_EQ(total, j["n_windows"].get<int64_t>());
  EXPECT_EQ(j["label"], "action");
  for (const char* key : {"nmi", "ari", "purity"}) {
    EXPECT_GT(j[key].get<double>(), 0.2)
        << key;  // far above chance for 12 actions
    EXPECT_LE(j[key].get<double>(), 1.0) << key;
  }
  ASSERT_EQ(j["ablation"].size(), 4u);
  Hdf5Reader h(work + "/clusters/clusters.h5");
  EXPECT_EQ(h.Shape("/assignment")[0], j["n_windows"].get<int64_t>());
  EXPECT_EQ(h.Shape("/centroids"), (std::vector<int64_t>{12, 12}));
  const std::string png = ReadFile(work + "/clusters/tsne.png");
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // Samples: every listed window as .npy joints and as a .bvh on the
  // target skeleton that reads back to the same positions.
  const Json samples = ReadJson(work + "/clusters/samples/index.json");
  ASSERT_GE(samples.size(), 12u);
  const std::string npy =
      work + "/clusters/" + samples[0]["file"].get<std::string>();
  const std::string bvh =
      work + "/clusters/" + samples[0]["bvh"].get<std::string>();
  const auto back =
      testing::RunComand("-q bvh --in " + bvh + " --out " + work + "/back.npy");
  ASSERT_EQ(back.status, 0) << back.output;
  std::vector<int64_t> sa, sb;
  const std::vector<float> a = ReadNpyAsFloat(npy, {-1, 22, 3}, true, &sa);
  const std::vector<float> b =
      ReadNpyAsFloat(work + "/back.npy", {-1, 22, 3}, true, &sb);
  ASSERT_EQ(sa, sb);
  float worst = 0;
  for (size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]));
  EXPECT_LT(worst, 1e-4f) << "BVH sample does not reproduce its joints (m)";
}

}  // namespace
}  // namespace comand
