// Determinism of the stage graph (architecture.md §4, issue #9 item 6) on a
// micro config written by the test (the whole graph in about 25 s on 2
// cores):
// - the same config, seed and thread count give identical output hashes for
//   every stage, and identical evaluate/metrics.json and clusters/report.json;
// - the stages without libtorch (ingest, windows, clusters on given latents,
//   ik on a given generation cache) and the metric math give the same bits
//   for 1 and 2 threads;
// - the libtorch stages (pae, l2m, t2l) are only reproducible at a fixed
//   thread count: their differences across 1 and 2 threads are measured and
//   printed, not asserted.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/file_util.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/npy_io.h"
#include "pipeline/core/text/word_vectors.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {

namespace fs = std::filesystem;

const char* const kStages[] = {"ingest",
                               "windows",
                               "pae",
                               "latents",
                               "clusters",
                               "l2m",
                               "t2l",
                               "generate",
                               "ik",
                               "evaluator",
                               "evaluate",
                               "report"};

// smoke.yaml cut down: 36 motions, a few training steps, two evaluate
// replications without the multi-action scoring, no gates. t2l reads hashed
// words; the evaluator reads the word vectors (scripts/fetch-word-vectors.sh).
const char* kMicroConfig = R"(device: cpu
threads: 1
seed: 3
ingest:
  source: synthetic
  mirror: false
  synthetic:
    num_motions: 36
    min_seconds: 2.0
    max_seconds: 4.0
windows:
  train_stride: 10
pae:
  hidden_channels: 4
  latent_channels: 2
  window_length: 41
  batch_size: 16
  steps: 20
clusters:
  k: 4
  n_init: 2
  ablation: false
  tsne_iterations: 250
  perplexity: 5
l2m:
  model_dim: 16
  ff_dim: 32
  num_layers: 1
  num_heads: 2
  max_frames: 60
  batch_size: 8
  steps: 10
t2l:
  text_features: hashed_bag
  model_dim: 16
  ff_dim: 32
  num_layers: 1
  num_heads: 2
  batch_size: 8
  steps: 10
evaluator:
  text_hidden: 8
  motion_hidden: 8
  movement_hidden: 8
  embedding_size: 8
  batch_size: 8
  steps: 10
evaluate:
  replications: 2
  crops_per_item: 4
  multiaction: false
generate:
  match_exact: true
  match_k: 2
  mm_num_samples: 2
  mm_num_repeats: 11
ik:
  method: analytic
)";

bool HaveTorchPlugin() {
  return fs::exists(testing::BinaryDir() + "/libcomand_torch.so");
}

bool HaveWordVectors() { return fs::exists(text::DefaultWordVectorsPath()); }

class Determinism : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HaveTorchPlugin()) GTEST_SKIP() << "no libtorch plugin in this build";
    dir_ = testing::TestDir();
    config_ = dir_ + "/micro.yaml";
    std::ofstream(config_) << kMicroConfig;
  }

  // `comand -q run micro.yaml --workdir WORK ARGS...`; asserts success.
  void Run(const std::string& work, const std::vector<std::string>& args) {
    std::vector<std::string> argv = {"-q", "run", config_, "--workdir", work};
    argv.insert(argv.end(), args.begin(), args.end());
    const testing::ProcessResult r = testing::RunComandCaptured(argv);
    ASSERT_TRUE(r.exited && r.exit_code == 0)
        << "run " << work << ": " << r.Describe() << "\n"
        << r.err;
  }

  std::string dir_, config_;
};

Json Outputs(const std::string& work, const std::string& stage) {
  return ReadJson(work + "/" + stage + "/stage.json")["outputs"];
}

double MaxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return INFINITY;
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::abs(static_cast<double>(a[i]) - b[i]));
  return m;
}

// Max |a - b| of a float dataset in two HDF5 files (inf when the shapes
// differ).
double H5Diff(const std::string& a,
              const std::string& b,
              const std::string& dataset) {
  const Hdf5Reader ra(a), rb(b);
  if (ra.Shape(dataset) != rb.Shape(dataset)) return INFINITY;
  return MaxAbsDiff(ra.ReadF32(dataset, ra.Shape(dataset)),
                    rb.ReadF32(dataset, rb.Shape(dataset)));
}

// Max |a - b| of the per-epoch training losses of two train.json files.
double LossDiff(const std::string& a, const std::string& b) {
  const Json ja = ReadJson(a)["epochs"], jb = ReadJson(b)["epochs"];
  if (ja.size() != jb.size()) return INFINITY;
  double m = 0;
  for (size_t e = 0; e < ja.size(); ++e) {
    m = std::max(m,
                 std::abs(ja[e]["train_loss"].get<double>() -
                          jb[e]["train_loss"].get<double>()));
  }
  return m;
}

void Report(const std::string& stage,
            const std::string& output,
            double diff,
            bool same_hash) {
  std::printf("[threads 1 vs 2] %-8s %-42s max abs diff %.3g%s\n",
              stage.c_str(),
              output.c_str(),
              diff,
              same_hash ? " (identical bytes)" : "");
  std::fflush(stdout);
}

TEST_F(Determinism, SameSeedAndThreadsGiveIdenticalArtifacts) {
  if (!HaveWordVectors()) GTEST_SKIP() << "no word vectors for the evaluator";
  const std::string a = dir_ + "/a", b = dir_ + "/b";
  ASSERT_NO_FATAL_FAILURE(Run(a, {"--set", "threads=2"}));
  ASSERT_NO_FATAL_FAILURE(Run(b, {"--set", "threads=2"}));
  for (const char* stage : kStages) {
    SCOPED_TRACE(stage);
    const Json outputs = Outputs(a, stage);
    EXPECT_FALSE(outputs.empty());
    EXPECT_EQ(outputs, Outputs(b, stage));
    // The hashes are those of the files on disk.
    for (const auto& [file, hash] : outputs.items()) {
      EXPECT_EQ(Sha256File(a + "/" + stage + "/" + file),
                hash.get<std::string>())
          << file;
    }
  }
  const std::string metrics = ReadFile(a + "/evaluate/metrics.json");
  EXPECT_EQ(metrics, ReadFile(b + "/evaluate/metrics.json"));
  EXPECT_EQ(ReadJson(a + "/evaluate/metrics.json")["replications"], 2);
  EXPECT_EQ(ReadFile(a + "/clusters/report.json"),
            ReadFile(b + "/clusters/report.json"));
  EXPECT_TRUE(fs::exists(a + "/report/table3.md"));
}

// Puts the outputs of `stage` in work directory `from` (the files and their
// hashes) into the same stage of `to`, keeping `to`'s parameter and input
// hashes: `to`'s later stages then run on `from`'s artifacts. The libtorch
// stages count the thread count among their parameters, so this is how a
// 2-thread run gets the 1-thread latents or generation cache.
void SpliceOutputs(const std::string& from,
                   const std::string& to,
                   const std::string& stage) {
  const std::string src = from + "/" + stage, dst = to + "/" + stage;
  Json record = ReadJson(dst + "/stage.json");
  const Json outputs = ReadJson(src + "/stage.json")["outputs"];
  for (const auto& [file, hash] : outputs.items()) {
    fs::copy_file(src + "/" + file,
                  dst + "/" + file,
                  fs::copy_options::overwrite_existing);
  }
  record["outputs"] = outputs;
  WriteJson(dst + "/stage.json", record);
}

// Removes the timing.json of `stages` in `work`: a stage that runs writes a
// new one, a reused stage does not (no hash covers timing.json).
void ForgetTimings(const std::string& work,
                   const std::vector<std::string>& stages) {
  for (const std::string& s : stages)
    fs::remove(work + "/" + s + "/timing.json");
}

// `stage` of `work` ran since ForgetTimings, at `threads` threads.
void ExpectRanAt(const std::string& work,
                 const std::string& stage,
                 int threads) {
  const std::string timing = work + "/" + stage + "/timing.json";
  ASSERT_TRUE(fs::exists(timing)) << stage << " was reused, not run";
  EXPECT_EQ(ReadJson(timing)["threads"], threads) << stage;
}

// The stages without libtorch give the same bits for 1 and 2 threads on the
// same inputs; the libtorch stages' differences are printed.
TEST_F(Determinism, ThreadCountsChangeOnlyTheTorchStages) {
  const std::string one = dir_ + "/one", two = dir_ + "/two";
  const std::string mixed = dir_ + "/mixed";
  // ik does not need the clusters: two targets.
  for (const char* until : {"clusters", "ik"}) {
    ASSERT_NO_FATAL_FAILURE(Run(one, {"--until", until, "--set", "threads=1"}));
    ASSERT_NO_FATAL_FAILURE(Run(two, {"--until", until, "--set", "threads=2"}));
  }
  // From scratch: ingest and windows identical.
  for (const char* stage : {"ingest", "windows"}) {
    EXPECT_EQ(ReadJson(two + "/" + stage + "/timing.json")["threads"], 2);
    EXPECT_EQ(Outputs(one, stage), Outputs(two, stage)) << stage;
  }
  Report("pae",
         "pae/train.json train_loss per epoch",
         LossDiff(one + "/pae/train.json", two + "/pae/train.json"),
         Outputs(one, "pae") == Outputs(two, "pae"));
  Report(
      "pae",
      "latents/latents.h5 /afb (PAE encoding)",
      H5Diff(one + "/latents/latents.h5", two + "/latents/latents.h5", "/afb"),
      Outputs(one, "latents") == Outputs(two, "latents"));

  // The 2-thread run on the 1-thread latents: clusters identical; l2m and
  // t2l retrained at 2 threads on the same latents, their effect measured.
  fs::copy(two, mixed, fs::copy_options::recursive);
  SpliceOutputs(one, mixed, "latents");
  ForgetTimings(mixed, {"clusters"});
  ASSERT_NO_FATAL_FAILURE(
      Run(mixed, {"--until", "clusters", "--set", "threads=2"}));
  ExpectRanAt(mixed, "clusters", 2);
  EXPECT_EQ(Outputs(one, "clusters"), Outputs(mixed, "clusters"));
  EXPECT_EQ(ReadFile(one + "/clusters/report.json"),
            ReadFile(mixed + "/clusters/report.json"));
  ForgetTimings(mixed, {"l2m", "t2l", "generate"});
  ASSERT_NO_FATAL_FAILURE(
      Run(mixed, {"--until", "generate", "--set", "threads=2"}));
  for (const char* stage : {"l2m", "t2l", "generate"})
    ExpectRanAt(mixed, stage, 2);
  for (const char* stage : {"l2m", "t2l"}) {
    Report(stage,
           std::string(stage) + "/train.json train_loss per epoch",
           LossDiff(one + "/" + stage + "/train.json",
                    mixed + "/" + stage + "/train.json"),
           Outputs(one, stage) == Outputs(mixed, stage));
  }
  for (const char* variant : {"comand", "comand_matched"}) {
    Report("l2m+t2l",
           std::string("generate/cache.h5 /") + variant + "/rows (joints)",
           H5Diff(one + "/generate/cache.h5",
                  mixed + "/generate/cache.h5",
                  std::string("/") + variant + "/rows"),
           false);
  }
  // ik at 2 threads on the 1-thread generation cache: identical.
  SpliceOutputs(one, mixed, "generate");
  ForgetTimings(mixed, {"ik"});
  ASSERT_NO_FATAL_FAILURE(Run(mixed, {"--until", "ik", "--set", "threads=2"}));
  ExpectRanAt(mixed, "ik", 2);
  EXPECT_EQ(Outputs(one, "ik"), Outputs(mixed, "ik"));
}

// `comand metrics --threads 1` and `--threads 2` print the same JSON.
TEST(DeterminismMetrics, MetricMathIdenticalAcrossThreadCounts) {
  const std::string dir = testing::TestDir();
  // 200 rows x 16: several R-precision blocks, a non-trivial FID.
  std::vector<float> text(200 * 16), motion(200 * 16), gt(150 * 16);
  for (size_t i = 0; i < text.size(); ++i) {
    text[i] = std::sin(0.731f * i) + 0.3f * std::cos(0.117f * i * i);
    motion[i] = text[i] + 0.4f * std::sin(2.71f * i);
  }
  for (size_t i = 0; i < gt.size(); ++i) gt[i] = std::cos(0.513f * i);
  WriteNpyF32(dir + "/t.npy", {200, 16}, text.data());
  WriteNpyF32(dir + "/m.npy", {200, 16}, motion.data());
  WriteNpyF32(dir + "/g.npy", {150, 16}, gt.data());
  std::string first;
  for (const char* threads : {"1", "2"}) {
    const testing::ProcessResult r = testing::RunComandCaptured({"metrics",
                                                                 "--text",
                                                                 dir + "/t.npy",
                                                                 "--motion",
                                                                 dir + "/m.npy",
                                                                 "--gt",
                                                                 dir + "/g.npy",
                                                                 "--seed",
                                                                 "5",
                                                                 "--threads",
                                                                 threads});
    ASSERT_TRUE(r.exited && r.exit_code == 0) << r.err;
    const Json j = Json::parse(r.out);
    EXPECT_GT(j["fid"].get<double>(), 0.0);
    if (first.empty()) {
      first = r.out;
    } else {
      EXPECT_EQ(r.out, first);
    }
  }
}

}  // namespace
}  // namespace comand
