// The `l2m` and `t2l` stages through the `comand` binary on the smoke
// config: they train, write train.json and loadable weights, and a run
// killed after a checkpoint resumes to identical outputs.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/json_io.h"
#include "pipeline/core/text/word_vectors.h"
#include "stages/l2m/torch/l2m_model.h"
#include "stages/t2l/torch/t2l_model.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {
namespace fs = std::filesystem;

std::string Smoke() { return testing::SourceDir() + "/configs/smoke.yaml"; }

// The smoke config with a small data set, one thread (the shared CPU makes
// two-thread timings erratic) and short budgets.
std::vector<std::string> SmallSets() {
  std::vector<std::string> sets = {"ingest.synthetic.num_motions=96",
                                   "pae.steps=60",
                                   "l2m.steps=24",
                                   "t2l.steps=24",
                                   "threads=1"};
  if (!fs::exists(text::DefaultWordVectorsPath()))
    sets.push_back("t2l.text_features=hashed_bag");
  return sets;
}

// Runs from the source tree: config paths (report.gates) are relative to
// the working directory.
class DualStages : public ::testing::Test {
 protected:
  void SetUp() override { fs::current_path(testing::SourceDir()); }
};

std::vector<std::string> Argv(const std::string& work,
                              const std::string& until,
                              const std::vector<std::string>& sets) {
  std::vector<std::string> argv = {testing::BinaryDir() + "/comand",
                                   "-q",
                                   "run",
                                   Smoke(),
                                   "--workdir",
                                   work,
                                   "--until",
                                   until};
  for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});
  return argv;
}

std::string Args(const std::vector<std::string>& argv) {
  std::string a;
  for (size_t i = 1; i < argv.size(); ++i) a += (i > 1 ? " " : "") + argv[i];
  return a;
}

TEST_F(DualStages, SmokeL2mAndT2lTrainAndSaveLoadableModels) {
  const std::string work = testing::TestDir();
  std::vector<std::string> sets = SmallSets();
  sets[2] = "l2m.steps=200";  // the smoke budgets
  sets[3] = "t2l.steps=300";
  for (const char* stage : {"l2m", "t2l"}) {
    const auto r = testing::RunComand(Args(Argv(work, stage, sets)));
    ASSERT_EQ(r.status, 0) << r.output;
    const Json train = ReadJson(work + "/" + stage + "/train.json");
    ASSERT_FALSE(train["epochs"].empty());
    const double first = train["epochs"][0]["train_loss"].get<double>();
    const double last = train["epochs"].back()["train_loss"].get<double>();
    std::printf(
        "%s: %lld parameters, train loss %.4f -> %.4f, val %.4f, "
        "kept epoch %lld of %zu\n",
        stage,
        static_cast<long long>(train["parameters"].get<int64_t>()),
        first,
        last,
        train["epochs"].back()["val_loss"].get<double>(),
        static_cast<long long>(train["kept_epoch"].get<int64_t>()),
        train["epochs"].size());
    EXPECT_LT(last, 0.8 * first) << stage;
    EXPECT_GE(train["kept_epoch"].get<int64_t>(), 0);
    EXPECT_TRUE(fs::exists(work + "/" + stage + "/model.pt"));
  }
  const Json l2m = ReadJson(work + "/l2m/train.json");
  EXPECT_EQ(l2m["parameters"].get<int64_t>(), 244035);
  torch_stages::L2mModel model = torch_stages::LoadL2mModel(work + "/l2m");
  const torch::Tensor x =
      torch_stages::DecodeLatents(model, torch::zeros({3, 12}), 60);
  EXPECT_EQ(x.sizes(), (std::vector<int64_t>{60, 67}));
  torch_stages::T2lModel t2l = torch_stages::LoadT2lModel(work + "/t2l");
  const torch_stages::T2lTextBackend backend(t2l->options);
  const torch::Tensor l = torch_stages::PredictLatents(
      t2l, backend, {"a", "person", "walks", "forward"}, 4);
  EXPECT_EQ(l.sizes(), (std::vector<int64_t>{4, 12}));
  EXPECT_TRUE(torch::isfinite(l).all().item<bool>());
}

// Kills the run right after each of the first two checkpoints of `stage`,
// then lets it finish: its outputs equal those of an uninterrupted run.
void KillAndResume(const std::string& stage) {
  const std::string dir = testing::TestDir();
  const std::vector<std::string> sets = SmallSets();
  ASSERT_TRUE(testing::RunProcess(Argv(dir + "/clean", stage, sets)));
  const Json expected =
      ReadJson(dir + "/clean/" + stage + "/stage.json")["outputs"];
  const std::vector<std::string> argv = Argv(dir + "/killed", stage, sets);
  const std::string state =
      dir + "/killed/" + stage + "/checkpoints/state.json";
  int resumed = 0;
  int64_t last_step = -1;
  for (int k = 0; k < 2; ++k) {
    resumed += testing::RunProcessKilledWhen(argv, [&] {
      if (!fs::exists(state)) return false;
      try {
        const Json j = ReadJson(state);
        if (!j.contains("step") || j["step"].get<int64_t>() <= last_step)
          return false;
        last_step = j["step"].get<int64_t>();
        return true;
      } catch (const std::exception&) {
        return false;
      }
    });
  }
  ASSERT_TRUE(testing::RunProcess(argv));
  EXPECT_EQ(resumed, 2) << "the kills did not land inside training";
  EXPECT_GT(
      ReadJson(dir + "/killed/" + stage + "/timing.json")["resumed_from_step"]
          .get<int64_t>(),
      0);
  EXPECT_EQ(ReadJson(dir + "/killed/" + stage + "/stage.json")["outputs"],
            expected);
}

TEST_F(DualStages, KilledL2mResumesToIdenticalWeights) { KillAndResume("l2m"); }

TEST_F(DualStages, KilledT2lResumesToIdenticalWeights) { KillAndResume("t2l"); }

}  // namespace
}  // namespace comand
