// The manifold stages (windows -> pae -> latents) end to end through the
// `comand` binary, which opens the torch plugin.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "pipeline/core/file_util.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/npy_io.h"
#include "stages/ingest/motion_store.h"
#include "stages/kmeans/label_metrics.h"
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

  // pae.seed alone reseeds the PAE: ingest and windows are reused, and
  // pae.seed equal to the run's seed (smoke: 7) gives the run's model back.
  const Json model = ReadJson(work + "/pae/stage.json")["outputs"];
  auto with_pae_seed = [&](int seed) {
    std::vector<std::string> sets = kSmall;
    sets.push_back("pae.seed=" + std::to_string(seed));
    const auto r =
        testing::RunComand("run " + Smoke() + " --workdir " + work +
                           " --until pae --set " + sets[0] + " --set " +
                           sets[1] + " --set " + sets[2] + " --set " + sets[3]);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("1 stages ran, 2 reused"), std::string::npos)
        << r.output;
    return ReadJson(work + "/pae/stage.json")["outputs"];
  };
  EXPECT_NE(with_pae_seed(2), model);
  EXPECT_EQ(with_pae_seed(7), model);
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

// Whole latent windows of locomotion with their oracles (Hz).
struct GaitWindows {
  std::vector<int64_t> rows;        // rows of latents.h5
  std::vector<int32_t> motion;      // their motions
  std::vector<double> cycle, step;  // f_step / 2 and f_step of the motion
};

// F (Hz) of latent channel `channel` of `c` on `w`'s windows.
std::vector<double> ChannelF(const RowMatrixXf& afb,
                             int c,
                             int channel,
                             const GaitWindows& w) {
  std::vector<double> f;
  for (int64_t i : w.rows) f.push_back(afb(i, c + channel));
  return f;
}

// Pearson correlation of x and y (same length, >= 2).
double Pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  double mx = 0, my = 0;
  for (size_t i = 0; i < n; ++i) mx += x[i] / n, my += y[i] / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy + 1e-300);
}

// Share of windows i with |f[i] - oracle[i]| <= tolerance.
double HitRate(const std::vector<double>& f,
               const std::vector<double>& oracle,
               double tolerance) {
  int hits = 0;
  for (size_t i = 0; i < f.size(); ++i)
    hits += std::abs(f[i] - oracle[i]) <= tolerance;
  return double(hits) / f.size();
}

// The best HitRate of a constant F on the PAE's band [0.5, 10] Hz.
double BestConstantHitRate(const std::vector<double>& oracle,
                           double tolerance) {
  double best = 0;
  for (int k = 50; k <= 1000; ++k)
    best = std::max(
        best,
        HitRate(
            std::vector<double>(oracle.size(), 0.01 * k), oracle, tolerance));
  return best;
}

// The cycle oracle with the motions' frequencies shuffled among them.
std::vector<double> ShuffledOracle(const GaitWindows& w) {
  std::map<int32_t, double> by_motion;
  for (size_t i = 0; i < w.rows.size(); ++i)
    by_motion[w.motion[i]] = w.cycle[i];
  std::vector<double> values;
  for (const auto& [m, f] : by_motion) values.push_back(f);
  std::shuffle(values.begin(), values.end(), std::mt19937(1));
  size_t k = 0;
  for (auto& [m, f] : by_motion) f = values[k++];
  std::vector<double> shuffled;
  for (int32_t m : w.motion) shuffled.push_back(by_motion[m]);
  return shuffled;
}

// The channel of `c` whose F correlates best with the cycle oracle on
// sets[0]; prints every channel's figures on `all`, sets[0] and sets[1].
int PickChannel(const RowMatrixXf& afb,
                int c,
                const GaitWindows (&sets)[2],
                const GaitWindows& all,
                double tolerance) {
  std::printf(
      "%zu whole windows (%zu held out); cycle oracle %.2f-%.2f Hz\n"
      "channel  mean A  mean F  |F-f_step/2|<=%.2f: all  held out  "
      "|F-f_step|<=%.2f  r(select)  r(held out)\n",
      all.rows.size(),
      sets[1].rows.size(),
      *std::min_element(all.cycle.begin(), all.cycle.end()),
      *std::max_element(all.cycle.begin(), all.cycle.end()),
      tolerance,
      tolerance);
  int channel = 0;
  std::vector<double> select_r(c);
  for (int k = 0; k < c; ++k) {
    const std::vector<double> f = ChannelF(afb, c, k, all),
                              f_held = ChannelF(afb, c, k, sets[1]);
    select_r[k] = Pearson(ChannelF(afb, c, k, sets[0]), sets[0].cycle);
    if (select_r[k] > select_r[channel]) channel = k;
    double a = 0;
    for (int64_t i : all.rows) a += afb(i, k) / all.rows.size();
    std::printf(
        "%7d  %6.3f  %6.2f  %26.0f%%  %8.0f%%  %15.0f%%  %9.2f  %11.2f\n",
        k,
        a,
        std::accumulate(f.begin(), f.end(), 0.0) / f.size(),
        100 * HitRate(f, all.cycle, tolerance),
        100 * HitRate(f_held, sets[1].cycle, tolerance),
        100 * HitRate(f, all.step, tolerance),
        select_r[k],
        Pearson(f_held, sets[1].cycle));
  }
  return channel;
}

// The PAE has a channel whose F is the gait-cycle frequency. The oracle:
// the generator's step_frequency counts foot contacts (one step = one
// contact, synth.h); a joint's position repeats once per gait cycle, a left
// and a right step (locomotion.cc: the legs and arms follow cos 2π·phase,
// phase in strides at f_step / 2; only the pelvis height bobs at f_step),
// so the oracle is f_cycle = f_step / 2 (docs/data.md).
// Walking alone draws f_step in [1.6, 2.06] Hz (locomotion.cc DrawWalk): a
// cycle of 0.80-1.03 Hz that a constant F = 0.9 Hz meets within 0.25 Hz on
// every window. Running (DrawRun, f_step 2.75-3.06 Hz) adds cycles of
// 1.38-1.53 Hz, so no constant meets the oracle on even 80% of the windows
// (asserted, with the other ways the test can fail: F = f_step, a shuffled
// oracle). The channel: the one whose F correlates best with the oracle on
// alternate clips of each action; the figures that must pass are taken on
// the other clips. The largest mean amplitude is no rule: with seed=9 that
// channel has a mean F of 0.54 Hz and no hit. F is a power-weighted mean of
// 0.5 Hz bins, so even a pure sinusoid at 0.8 Hz reads 0.84-1.28 Hz with its
// phase: 0.25 Hz is tight. The rhythm is in the features themselves: an
// untrained PAE (pae.steps=1) also passes (98%), so this guards the
// windows, the FFT layer and the cycle-vs-step oracle, not training quality.
TEST(Manifold, WalkingFrequencyFollowsTheGaitCycle) {
  constexpr int kC = 8;                // latent channels
  constexpr double kTolerance = 0.25;  // Hz
  const std::string work = testing::TestDir();
  const auto r = testing::RunComand(Args(Smoke(),
                                         work,
                                         {"ingest.synthetic.actions=[walk,run]",
                                          "ingest.synthetic.num_motions=60",
                                          "pae.steps=1200",
                                          "pae.hidden_channels=22",
                                          "pae.latent_channels=8"}));
  ASSERT_EQ(r.status, 0) << r.output;
  const stages::MotionStore store =
      stages::ReadMotionStore(work + "/ingest/motions.h5");
  Hdf5Reader latents(work + "/latents/latents.h5");
  const RowMatrixXf afb = latents.ReadMatrixF32("/afb", 3 * kC);
  const auto motion = latents.ReadI32("/window_motion");
  const auto clamped = latents.ReadI32("/window_clamped");
  // Whole windows (no edge-replicated frame); [0] picks the channel, [1]
  // is held out: alternate clips of each action.
  std::vector<int> half(store.motions.size());
  std::map<int32_t, int> clips;
  for (size_t m = 0; m < store.motions.size(); ++m)
    half[m] = clips[store.motions[m].content]++ % 2;
  GaitWindows all, sets[2];
  for (int64_t i = 0; i < afb.rows(); ++i) {
    if (clamped[i] != 0) continue;
    const double f_step = store.motions[motion[i]].step_frequency;
    ASSERT_TRUE(std::isfinite(f_step)) << "motion " << motion[i];
    for (GaitWindows* w : {&all, &sets[half[motion[i]]]}) {
      w->rows.push_back(i);
      w->motion.push_back(motion[i]);
      w->cycle.push_back(f_step / 2);
      w->step.push_back(f_step);
    }
  }
  ASSERT_GE(sets[0].rows.size(), 40u);
  ASSERT_GE(sets[1].rows.size(), 40u);

  const int channel = PickChannel(afb, kC, sets, all, kTolerance);
  const std::vector<double> f = ChannelF(afb, kC, channel, sets[1]);
  const double cycle = HitRate(f, sets[1].cycle, kTolerance),
               cycle_all = HitRate(
                   ChannelF(afb, kC, channel, all), all.cycle, kTolerance),
               step = HitRate(f, sets[1].step, kTolerance),
               shuffled = HitRate(f, ShuffledOracle(sets[1]), kTolerance),
               constant = BestConstantHitRate(sets[1].cycle, kTolerance),
               pearson = Pearson(f, sets[1].cycle);
  RecordProperty("channel", channel);
  RecordProperty("within_quarter_hz_of_cycle", std::to_string(cycle));
  RecordProperty("within_quarter_hz_of_cycle_all", std::to_string(cycle_all));
  RecordProperty("within_quarter_hz_of_step", std::to_string(step));
  RecordProperty("within_quarter_hz_of_shuffled", std::to_string(shuffled));
  RecordProperty("best_constant_within_quarter_hz", std::to_string(constant));
  RecordProperty("pearson_r_cycle", std::to_string(pearson));
  std::printf(
      "channel %d on held-out windows: |F - f_step/2| <= %.2f Hz on %.0f%% "
      "(all whole windows %.0f%%), r = %.2f; the same bound: f_step %.0f%%, "
      "shuffled oracle %.0f%%, best constant F %.0f%%\n",
      channel,
      kTolerance,
      100 * cycle,
      100 * cycle_all,
      pearson,
      100 * step,
      100 * shuffled,
      100 * constant);
  EXPECT_GE(cycle, 0.8);
  EXPECT_GE(cycle_all, 0.8);
  EXPECT_GE(pearson, 0.8);
  // The test can fail: these would pass it if they were >= 0.8.
  EXPECT_LT(step, 0.8);
  EXPECT_LT(shuffled, 0.8);
  EXPECT_LT(constant, 0.8);
}

// The rows of a TSV file, split at tabs; the header first.
std::vector<std::vector<std::string>> ReadTsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, '\t');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

void ExpectPngFile(const std::string& path) {
  ASSERT_TRUE(fs::exists(path)) << path;
  const std::string png = ReadFile(path);
  ASSERT_GT(png.size(), 33u) << path;
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
  EXPECT_EQ(png.substr(12, 4), "IHDR") << path;
}

// labels.tsv, motions.tsv and table1.md of a clusters run with report `j`.
void ExpectLabelFiles(const std::string& work, const Json& j) {
  const std::string dir = work + "/clusters/";
  const auto labels = ReadTsv(dir + "labels.tsv");
  ASSERT_EQ(labels.size(), j["n_windows"].get<size_t>() + 1);
  EXPECT_EQ(labels[0],
            (std::vector<std::string>{"motion",
                                      "window",
                                      "start_s",
                                      "end_s",
                                      "cluster",
                                      "cluster_name",
                                      "distance",
                                      "outlier"}));
  const int64_t k = j["k"].get<int64_t>();
  std::set<std::string> motions;
  int64_t outliers = 0;
  for (size_t r = 1; r < labels.size(); ++r) {
    const auto& row = labels[r];
    ASSERT_EQ(row.size(), 8u) << "row " << r;
    motions.insert(row[0]);
    const double start = std::stod(row[2]), end = std::stod(row[3]);
    EXPECT_EQ(start, std::stod(row[1]));  // window j stands for second j
    EXPECT_GT(end, start);
    EXPECT_LE(end - start, 1.0);
    const int64_t c = std::stoll(row[4]);
    ASSERT_GE(c, 0);
    ASSERT_LT(c, k);
    EXPECT_EQ(row[5], j["clusters"][c]["name"].get<std::string>());
    EXPECT_GE(std::stod(row[6]), 0.0);
    ASSERT_TRUE(row[7] == "0" || row[7] == "1") << row[7];
    outliers += row[7] == "1";
  }
  EXPECT_EQ(outliers, j["n_outliers"].get<int64_t>());
  const auto per_motion = ReadTsv(dir + "motions.tsv");
  ASSERT_EQ(per_motion.size(), motions.size() + 1);
  EXPECT_EQ(
      per_motion[0],
      (std::vector<std::string>{"motion", "frames", "seconds", "segments"}));
  for (size_t r = 1; r < per_motion.size(); ++r) {
    ASSERT_EQ(per_motion[r].size(), 4u);
    EXPECT_TRUE(motions.count(per_motion[r][0]));
    EXPECT_DOUBLE_EQ(std::stod(per_motion[r][2]),
                     std::stod(per_motion[r][1]) / 20.0);
    EXPECT_NE(per_motion[r][3].find("0\xe2\x80\x93"), std::string::npos);
  }
  // table1.md: k rows, each with its picture.
  std::stringstream table(ReadFile(dir + "table1.md"));
  int64_t rows = 0;
  for (std::string line; std::getline(table, line);) {
    if (line.size() < 3 || line[0] != '|' || !std::isdigit(line[2])) continue;
    ++rows;
    const size_t open = line.find("](");
    ASSERT_NE(open, std::string::npos) << line;
    ExpectPngFile(dir + line.substr(open + 2, line.find(')', open) - open - 2));
  }
  EXPECT_EQ(rows, k);
  EXPECT_NE(ReadFile(dir + "table1.md").find("**name quality**"),
            std::string::npos);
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
  // Every feature kind; no afb_paper row at the paper's defaults.
  ASSERT_EQ(j["ablation"].size(), 6u);
  const std::map<std::string, int64_t> dims = {{"afb", 12},
                                               {"afb_speed", 12},
                                               {"afb_phase", 20},
                                               {"pca_raw", 12},
                                               {"mean_std", 134},
                                               {"mean_std_pca", 12}};
  for (const Json& a : j["ablation"]) {
    const std::string kind = a["features"].get<std::string>();
    ASSERT_TRUE(dims.count(kind)) << kind;
    EXPECT_EQ(a["dims"].get<int64_t>(), dims.at(kind)) << kind;  // 3C = 12
    EXPECT_EQ(a["fit"], "all");
    EXPECT_EQ(a["score"], "all");
    EXPECT_GT(a["nmi"].get<double>(), 0.1) << kind;
  }
  EXPECT_EQ(j["quality"]["all"]["nmi"], j["nmi"]);
  EXPECT_EQ(j["n_outliers"], 0);
  ASSERT_TRUE(j["name_quality"].is_number());
  EXPECT_GE(j["name_quality"].get<double>(), 0.0);
  EXPECT_LE(j["name_quality"].get<double>(), 1.0);
  ExpectLabelFiles(work, j);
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

  // score: test without test-split motions is an error naming the key.
  const stages::MotionStore store =
      stages::ReadMotionStore(work + "/ingest/motions.h5");
  if (store.IndicesOf(stages::Split::kTest).empty()) {
    const auto no_test = testing::RunComand(
        "-q run " + Smoke() + " --workdir " + work +
        " --until clusters --set ingest.synthetic.num_motions=72 --set "
        "pae.steps=150 --set clusters.score=test");
    EXPECT_NE(no_test.status, 0);
    EXPECT_NE(no_test.output.find(
                  "clusters.score: test: none of the " +
                  std::to_string(j["n_windows"].get<int64_t>()) +
                  " clustered windows belongs to a test-split motion"),
              std::string::npos)
        << no_test.output;
  }
}

// fit: train, score: test and outliers: sigma on the smoke run (with test
// motions: 72 motions split 48/12/12), with pca_raw as the clustered
// features: every window gets a cluster, the figures are
// those of the test windows alone, and the flags follow the 2 sigma rule.
TEST(Clusters, TrainFitTestScoreAndSigmaOutliers) {
  const std::string work = testing::TestDir();
  const auto r = testing::RunComand(
      "-q run " + Smoke() + " --workdir " + work +
      " --until clusters --set ingest.synthetic.num_motions=72 --set "
      "ingest.split_fractions=[0.7,0.15,0.15] --set "
      "pae.steps=150 --set clusters.fit=train --set clusters.score=test --set "
      "clusters.outliers=sigma --set clusters.outlier_sigma=2 --set "
      "clusters.features=pca_raw --set clusters.seed=11");
  ASSERT_EQ(r.status, 0) << r.output;
  const Json j = ReadJson(work + "/clusters/report.json");
  EXPECT_EQ(j["fit"], "train");
  EXPECT_EQ(j["score"], "test");
  EXPECT_EQ(j["seed"], 11);
  Hdf5Reader h(work + "/clusters/clusters.h5");
  EXPECT_EQ(h.Shape("/features")[1], 12);  // pca_raw: 3C
  ExpectLabelFiles(work, j);               // a cluster for every window

  // The top-level figures are those of the test-split windows alone.
  const stages::MotionStore store =
      stages::ReadMotionStore(work + "/ingest/motions.h5");
  std::map<std::string, const stages::MotionRecord*> by_name;
  for (const auto& m : store.motions) by_name[m.name] = &m;
  const auto labels = ReadTsv(work + "/clusters/labels.tsv");
  std::vector<int32_t> cluster, content;
  std::map<int64_t, std::vector<double>> distances;
  int64_t train = 0;
  for (size_t i = 1; i < labels.size(); ++i) {
    const stages::MotionRecord& m = *by_name.at(labels[i][0]);
    train += m.split == stages::Split::kTrain;
    distances[std::stoll(labels[i][4])].push_back(std::stod(labels[i][6]));
    if (m.split != stages::Split::kTest) continue;
    cluster.push_back(std::stoi(labels[i][4]));
    content.push_back(m.content);
  }
  ASSERT_GT(train, 0);
  ASSERT_LT(train, static_cast<int64_t>(labels.size()) - 1);
  ASSERT_FALSE(cluster.empty());
  EXPECT_NEAR(j["nmi"].get<double>(),
              clusters::NormalizedMutualInfo(cluster, content),
              1e-12);
  EXPECT_NEAR(j["ari"].get<double>(),
              clusters::AdjustedRandIndex(cluster, content),
              1e-12);
  EXPECT_EQ(j["quality"]["test"]["nmi"], j["nmi"]);
  EXPECT_NE(j["quality"]["all"]["nmi"], j["nmi"]);
  EXPECT_TRUE(j["quality"].contains("all_inliers"));
  EXPECT_TRUE(j["quality"].contains("test_inliers"));

  // Outliers: d > mean + 2 std of the cluster's distances (printed to 4
  // decimals, so flags within 1e-3 of the threshold are not checked).
  int64_t flagged = 0;
  for (size_t i = 1; i < labels.size(); ++i) {
    const std::vector<double>& d = distances[std::stoll(labels[i][4])];
    double mean = 0, var = 0;
    for (double v : d) mean += v / d.size();
    for (double v : d) var += (v - mean) * (v - mean) / d.size();
    const double threshold = mean + 2 * std::sqrt(var),
                 di = std::stod(labels[i][6]);
    flagged += labels[i][7] == "1";
    if (std::abs(di - threshold) > 1e-3) {
      EXPECT_EQ(labels[i][7] == "1", di > threshold) << "row " << i;
    }
  }
  EXPECT_GT(flagged, 0);
  int64_t per_cluster = 0;
  for (const Json& c : j["clusters"])
    per_cluster += c["outliers"].get<int64_t>();
  EXPECT_EQ(per_cluster, flagged);
  // The ablation adds afb as the paper ran it (raw F, fitted on all).
  ASSERT_EQ(j["ablation"].size(), 7u);
  EXPECT_EQ(j["ablation"][6]["features"], "afb_paper");
  EXPECT_EQ(j["ablation"][6]["fit"], "all");
  EXPECT_EQ(j["ablation"][0]["fit"], "train");
  EXPECT_EQ(j["ablation"][0]["score"], "test");
}

}  // namespace
}  // namespace comand
