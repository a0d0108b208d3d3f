// Evaluator training (evaluation.md §4, §11.3) on synthetic data: text
// inputs, batches, the contrastive loss, R-precision, learning to retrieve,
// and resuming from a checkpoint.

#include "eval/torch/evaluator_train.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/checkpoint.h"
#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/text/captions.h"
#include "tests/testing/test_util.h"

namespace comand::eval_torch {
namespace {

const std::vector<std::string> kVerbs = {"walk",
                                         "run",
                                         "jump",
                                         "kick",
                                         "punch",
                                         "wave",
                                         "squat",
                                         "sit",
                                         "turn",
                                         "throw",
                                         "dance",
                                         "climb"};
const std::vector<std::string> kAdverbs = {"slowly", "quickly", "happily"};

// A small word table: sos, eos, unk, the verbs, adverbs and a few others,
// with fixed random 100-d vectors.
WordTable SyntheticTable() {
  std::vector<std::string> words = {
      "sos", "eos", "unk", "a", "person", "man", "the"};
  words.insert(words.end(), kVerbs.begin(), kVerbs.end());
  words.insert(words.end(), kAdverbs.begin(), kAdverbs.end());
  std::mt19937 rng(11);
  std::normal_distribution<float> n(0.0f, 0.3f);
  std::vector<float> v(words.size() * 100);
  for (float& x : v) x = n(rng);
  return WordTable(words, v, 100);
}

// Clips of 36 kinds (verb × adverb): the motion of verb c is a sum of
// sinusoids with verb-specific per-dimension amplitudes and phases, at an
// adverb-specific frequency, plus noise; lengths 40..196 frames.
std::vector<EvaluatorClip> SyntheticClips(const WordTable& table,
                                          int per_kind,
                                          uint64_t seed) {
  std::mt19937 pattern_rng(5);  // the same patterns for every split
  std::normal_distribution<float> n01(0.0f, 1.0f);
  std::vector<Eigen::VectorXf> amp, phase;
  for (size_t c = 0; c < kVerbs.size(); ++c) {
    Eigen::VectorXf a(263), p(263);
    for (int d = 0; d < 263; ++d) {
      a[d] = n01(pattern_rng);
      p[d] = 3.0f * n01(pattern_rng);
    }
    amp.push_back(a);
    phase.push_back(p);
  }
  const float freq[] = {0.4f, 1.2f, 2.5f};
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> length(40, 196);
  std::normal_distribution<float> noise(0.0f, 0.2f);
  std::vector<EvaluatorClip> clips;
  for (size_t c = 0; c < kVerbs.size(); ++c) {
    for (size_t k = 0; k < kAdverbs.size(); ++k) {
      for (int i = 0; i < per_kind; ++i) {
        EvaluatorClip clip;
        const int l = length(rng);
        clip.motion.resize(l, 263);
        for (int t = 0; t < l; ++t) {
          for (int d = 0; d < 263; ++d) {
            clip.motion(t, d) =
                amp[c][d] * std::sin(2.0f * static_cast<float>(M_PI) * freq[k] *
                                         t / 20.0f +
                                     phase[c][d]) +
                noise(rng);
          }
        }
        for (const char* subject : {"a/DET person/NOUN", "the/DET man/NOUN"}) {
          const std::string tokens = std::string(subject) + " " + kVerbs[c] +
                                     "/VERB " + kAdverbs[k] + "/ADV";
          clip.texts.push_back(
              MakeTextInput(text::ParseTokens("test", tokens), table));
        }
        clips.push_back(std::move(clip));
      }
    }
  }
  return clips;
}

EvaluatorOptions SmokeOptions() {
  EvaluatorOptions o;
  o.text_hidden = o.motion_hidden = o.movement_hidden = 64;
  o.embedding_size = 32;
  o.batch_size = 32;
  o.steps = 300;
  o.lr = 1e-3;
  return o;
}

EvaluatorSizes SizesOf(const EvaluatorOptions& o, int64_t dim_word) {
  EvaluatorSizes s;
  s.movement_hidden = s.movement_latent = o.movement_hidden;
  s.motion_hidden = o.motion_hidden;
  s.text_hidden = o.text_hidden;
  s.embedding_size = o.embedding_size;
  s.dim_word = dim_word;
  return s;
}

TEST(EvaluatorOptions, ReadsAndRejectsBadValues) {
  const auto read = [](const std::string& yaml) {
    return ReadEvaluatorOptions(
        Config::FromString("t.yaml", "evaluator:\n" + yaml)
            .Section("evaluator"));
  };
  const EvaluatorOptions o = read("  text_hidden: 64\n  steps: 300\n");
  EXPECT_EQ(o.text_hidden, 64);
  EXPECT_EQ(o.motion_hidden, 1024);
  EXPECT_EQ(o.steps, 300);
  EXPECT_DOUBLE_EQ(o.margin, 10.0);
  EXPECT_EQ(o.ToJson().at("text_hidden"), 64);
  EXPECT_EQ(read("  weights: w.h5\n").ToJson(), (Json{{"weights", "w.h5"}}));
  for (const auto& [yaml, message] :
       std::vector<std::pair<std::string, std::string>>{
           {"  batch_size: 1\n",
            "t.yaml:2: evaluator.batch_size: must be > 1, got 1"},
           {"  embedding_size: 0\n", "evaluator.embedding_size: must be > 0"},
           {"  lr: -1\n", "evaluator.lr: must be > 0"},
           {"  hidden: 3\n", "hidden"}}) {
    try {
      read(yaml);
      FAIL() << "expected InputError for " << yaml;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos)
          << e.what();
    }
  }
}

TEST(EvaluatorTrain, TextInputFollowsTheProtocol) {
  const WordTable table = SyntheticTable();
  const TextInput t = MakeTextInput(
      text::ParseTokens("t", "a/DET man/NOUN zzz/VERB walk/VERB forward/ADV"),
      table);
  ASSERT_EQ(t.words.size(), 22u);
  EXPECT_EQ(t.length, 7);
  EXPECT_EQ(t.words[0], table.Find("sos"));
  EXPECT_EQ(t.pos[0], 14);
  EXPECT_EQ(t.pos[1], 2);                    // DET
  EXPECT_EQ(t.words[3], table.Find("unk"));  // unknown word → unk/OTHER
  EXPECT_EQ(t.pos[3], 14);
  EXPECT_EQ(t.pos[4], 12);                   // walk: Act_VIP
  EXPECT_EQ(t.words[5], table.Find("unk"));  // "forward" is not in the table
  EXPECT_EQ(t.pos[5], 14);
  EXPECT_EQ(t.words[6], table.Find("eos"));
  EXPECT_EQ(t.words[21], table.Find("unk"));
  // More than 20 tokens: the first 20, wrapped.
  std::string many;
  for (int i = 0; i < 25; ++i) many += "a/DET ";
  EXPECT_EQ(MakeTextInput(text::ParseTokens("t", many), table).length, 22);
}

TEST(EvaluatorTrain, BatchCropsAreMultiplesOfFourAndZeroPadded) {
  const WordTable table = SyntheticTable();
  const std::vector<EvaluatorClip> clips = SyntheticClips(table, 1, 1);
  std::mt19937_64 rng(3);
  std::vector<int64_t> idx(clips.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  const EvaluatorBatch b =
      MakeEvaluatorBatch(clips, idx, table, &rng, torch::kCPU);
  ASSERT_EQ(b.motions.sizes(), (torch::IntArrayRef{36, 196, 263}));
  int doubles = 0;
  for (size_t i = 0; i < idx.size(); ++i) {
    const int64_t m = b.m_lens[i].item<int64_t>();
    const int64_t l = clips[i].motion.rows();
    EXPECT_EQ(m % 4, 0);
    EXPECT_TRUE(m == l / 4 * 4 || m == (l / 4 - 1) * 4) << m << " of " << l;
    doubles += m != l / 4 * 4;
    EXPECT_EQ(b.motions[i].narrow(0, m, 196 - m).abs().sum().item<float>(), 0);
    EXPECT_EQ(b.cap_lens[i].item<int64_t>(), 6);
  }
  EXPECT_GT(doubles, 3);
  EXPECT_LT(doubles, 24);
  EXPECT_EQ(b.pos.sum().item<float>(), 36 * 22);
}

TEST(EvaluatorTrain, TensorHelpersMatchTheBatch) {
  const WordTable table = SyntheticTable();
  const std::vector<EvaluatorClip> clips = SyntheticClips(table, 1, 1);
  std::vector<TextInput> texts;
  std::vector<const RowMatrixXf*> motions;
  RowMatrixXf cropped = clips[1].motion.topRows(40);
  for (int i = 0; i < 3; ++i) texts.push_back(clips[i].texts[0]);
  motions = {&clips[0].motion, &cropped};
  torch::Tensor w, p, c, m, l;
  MakeTextTensors(texts, table, torch::kCPU, &w, &p, &c);
  EXPECT_EQ(w.sizes(), (torch::IntArrayRef{3, 22, 100}));
  EXPECT_EQ(c[0].item<int64_t>(), 6);
  EXPECT_EQ(p.sum().item<float>(), 3 * 22);
  EXPECT_EQ(w[0][1][0].item<float>(), table.Vector(table.Find("a"))[0]);
  MakeMotionTensors(motions, torch::kCPU, &m, &l);
  EXPECT_EQ(m.sizes(), (torch::IntArrayRef{2, 196, 263}));
  EXPECT_EQ(l[1].item<int64_t>(), 40);
  EXPECT_EQ(m[1].narrow(0, 40, 156).abs().sum().item<float>(), 0);
  EXPECT_EQ(m[1][39][5].item<float>(), cropped(39, 5));
}

TEST(EvaluatorTrain, ContrastiveLossAndRPrecision) {
  const torch::Tensor t = torch::tensor({{0.0f, 0.0f}, {3.0f, 4.0f}});
  const torch::Tensor m = torch::tensor({{0.0f, 0.0f}, {3.0f, 4.0f}});
  // Positives at distance ~0; negatives (shift 1) at distance 5, margin 10:
  // (10 - 5)^2 = 25.
  EXPECT_NEAR(ContrastiveLoss(t, m, 10.0, 1).item<float>(), 25.0, 1e-3);
  // Shift 0 treats the positives as negatives: 10^2.
  EXPECT_NEAR(ContrastiveLoss(t, m, 10.0, 0).item<float>(), 100.0, 1e-2);
  const torch::Tensor e = torch::eye(4);
  const auto rp = RPrecision(e, e, 4);
  EXPECT_DOUBLE_EQ(rp[0], 1.0);
  // Motions in reverse order: row i's own motion is the farthest... all at
  // distance sqrt(2) except row i of the reversed set.
  const auto rp2 = RPrecision(e, e.flip({0}), 4);
  EXPECT_DOUBLE_EQ(rp2[2], 1.0);  // ties: strictly-closer rank is 0
}

// The acceptance test of issue #7: training reaches validation R@3 >= 0.5
// (chance 3/32) on synthetic data.
TEST(EvaluatorTrain, LearnsToRetrieveOnSyntheticData) {
  torch::manual_seed(0);
  const WordTable table = SyntheticTable();
  const std::vector<EvaluatorClip> train = SyntheticClips(table, 6, 1);
  const std::vector<EvaluatorClip> val = SyntheticClips(table, 2, 2);
  const EvaluatorOptions o = SmokeOptions();
  Evaluator model(SizesOf(o, table.Dim()));
  const ValidationResult before =
      Validate(model, val, table, o, 0, torch::kCPU);
  const auto start = std::chrono::steady_clock::now();
  const TrainResult r =
      TrainEvaluator(model, o, train, val, table, 0, torch::kCPU);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  std::printf(
      "evaluator training: %lld steps in %.1f s, val loss %.3f -> "
      "%.3f, val R@1/2/3 %.3f/%.3f/%.3f (pool %lld, %lld items; "
      "before %.3f), kept epoch %lld\n",
      static_cast<long long>(r.steps),
      seconds,
      before.loss,
      r.validation.loss,
      r.validation.r_precision[0],
      r.validation.r_precision[1],
      r.validation.r_precision[2],
      static_cast<long long>(r.validation.pool),
      static_cast<long long>(r.validation.items),
      before.r_precision[2],
      static_cast<long long>(r.kept_epoch));
  RecordProperty("val_r3", std::to_string(r.validation.r_precision[2]));
  RecordProperty("seconds", std::to_string(seconds));
  EXPECT_EQ(r.validation.pool, 32);
  EXPECT_GE(r.validation.r_precision[2], 0.5);
  EXPECT_LT(r.validation.loss, before.loss);
  ASSERT_FALSE(r.epochs.empty());
  EXPECT_EQ(r.epochs.back()["steps"].get<int64_t>(), 300);
}

// A run resumed from its checkpoint ends with the parameters of the
// uninterrupted run.
TEST(EvaluatorTrain, ResumeRepeatsTheUninterruptedRun) {
  const std::string dir = testing::TestDir();
  const WordTable table = SyntheticTable();
  const std::vector<EvaluatorClip> train = SyntheticClips(table, 1, 1);
  const std::vector<EvaluatorClip> val = SyntheticClips(table, 1, 2);
  EvaluatorOptions o = SmokeOptions();
  o.text_hidden = o.motion_hidden = o.movement_hidden = 16;
  o.embedding_size = 8;
  o.batch_size = 12;  // 3 steps per epoch
  o.steps = 6;
  torch::manual_seed(4);
  Evaluator full(SizesOf(o, 100));
  const TrainResult a =
      TrainEvaluator(full, o, train, val, table, 9, torch::kCPU);

  EvaluatorOptions half = o;
  half.steps = 3;
  {
    CheckpointStore store(dir + "/ckpt", "key");
    torch::manual_seed(4);
    Evaluator first(SizesOf(o, 100));
    TrainEvaluator(first, half, train, val, table, 9, torch::kCPU, &store);
    ASSERT_EQ(store.LatestStep().value_or(-1), 3);
  }
  CheckpointStore store(dir + "/ckpt", "key");
  torch::manual_seed(123);  // other initial values: all come from the file
  Evaluator resumed(SizesOf(o, 100));
  const TrainResult b =
      TrainEvaluator(resumed, o, train, val, table, 9, torch::kCPU, &store);
  EXPECT_EQ(b.resumed_from_step, 3);
  ASSERT_EQ(a.epochs.size(), b.epochs.size());
  EXPECT_EQ(a.kept_epoch, b.kept_epoch);
  for (size_t i = 0; i < a.epochs.size(); ++i) {
    EXPECT_DOUBLE_EQ(a.epochs[i]["train_loss"].get<double>(),
                     b.epochs[i]["train_loss"].get<double>())
        << i;
  }
  const auto pa = full->parameters(), pb = resumed->parameters();
  for (size_t i = 0; i < pa.size(); ++i)
    EXPECT_TRUE(torch::equal(pa[i], pb[i])) << i;
}

}  // namespace
}  // namespace comand::eval_torch
