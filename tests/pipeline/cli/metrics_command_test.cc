// `comand metrics` end to end: JSON keys and values against the library,
// and the input errors (architecture.md §2).

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "eval/metrics.h"
#include "eval/protocol.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/npy_io.h"
#include "tests/eval/eval_test_util.h"
#include "tests/testing/test_util.h"

namespace comand::eval {
namespace {

using comand::testing::RunComand;
using comand::testing::TestDir;
using testing::RandomNormal;

class MetricsCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TestDir();
    text_ = RandomNormal<float>(100, 16, 1);
    motion_ = text_ + RandomNormal<float>(100, 16, 2, 0.5);
    gt_ = RandomNormal<float>(90, 16, 3);
    Write("text.npy", text_);
    Write("motion.npy", motion_);
    Write("gt.npy", gt_);
  }
  void Write(const std::string& name, const RowMatrix<float>& m) {
    WriteNpyF32(path(name), {m.rows(), m.cols()}, m.data());
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }

  std::string dir_;
  RowMatrix<float> text_, motion_, gt_;
};

TEST_F(MetricsCommandTest, Nominal) {
  const auto r =
      RunComand("metrics --text " + path("text.npy") + " --motion " +
                path("motion.npy") + " --gt " + path("gt.npy") + " --seed 7");
  ASSERT_EQ(r.status, 0) << r.output;
  const Json j = Json::parse(r.output);
  // Diversity over min(300, floor(90 / 2)) = 45 pairs.
  const PassResult lib = EvaluatePass(text_, motion_, &gt_, 32, 45, 7u);
  ASSERT_TRUE(j.contains("r_precision"));
  ASSERT_EQ(j["r_precision"].size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(j["r_precision"][k].get<double>(), lib.matching.r_precision[k]);
  }
  EXPECT_EQ(j["matching_score"].get<double>(), lib.matching.matching_score);
  EXPECT_EQ(j["fid"].get<double>(), lib.fid);  // the same code, same bits
  EXPECT_EQ(j["diversity"].get<double>(), lib.diversity);
  EXPECT_EQ(j["diversity_gt"].get<double>(), lib.diversity_gt);
  EXPECT_EQ(j["diversity_times"].get<int64_t>(), 45);
  EXPECT_EQ(j["n_evaluated"].get<int64_t>(), 96);  // 3 blocks, 4 dropped
  EXPECT_EQ(j["seed"].get<int64_t>(), 7);
}

TEST_F(MetricsCommandTest, WithoutGroundTruthOnlyMatching) {
  const auto r = RunComand("metrics --text " + path("text.npy") + " --motion " +
                           path("motion.npy"));
  ASSERT_EQ(r.status, 0) << r.output;
  const Json j = Json::parse(r.output);
  EXPECT_TRUE(j.contains("r_precision"));
  EXPECT_TRUE(j.contains("matching_score"));
  EXPECT_FALSE(j.contains("fid"));
  EXPECT_FALSE(j.contains("diversity"));
}

TEST_F(MetricsCommandTest, Float64InputAndSeedChangesDiversity) {
  const RowMatrix<double> t = text_.cast<double>(), m = motion_.cast<double>();
  WriteNpyF64(path("text64.npy"), {t.rows(), t.cols()}, t.data());
  WriteNpyF64(path("motion64.npy"), {m.rows(), m.cols()}, m.data());
  const std::string base = "metrics --text " + path("text64.npy") +
                           " --motion " + path("motion64.npy") + " --gt " +
                           path("gt.npy");
  const auto a = RunComand(base + " --seed 1");
  const auto b = RunComand(base + " --seed 2");
  ASSERT_EQ(a.status, 0) << a.output;
  ASSERT_EQ(b.status, 0) << b.output;
  const Json ja = Json::parse(a.output), jb = Json::parse(b.output);
  EXPECT_EQ(ja["dtype"], "float64");
  EXPECT_EQ(ja["fid"], jb["fid"]);
  EXPECT_NE(ja["diversity"], jb["diversity"]);
  EXPECT_EQ(RunComand(base + " --seed 1").output, a.output);  // reproducible
}

TEST_F(MetricsCommandTest, RejectsBadInput) {
  const std::string text = " --text " + path("text.npy");
  // Shape mismatch: 100 x 16 vs 90 x 16.
  auto r = RunComand("metrics" + text + " --motion " + path("gt.npy"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(path("gt.npy")), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected the shape"), std::string::npos);
  // NaN.
  RowMatrix<float> nan = motion_;
  nan(4, 2) = std::numeric_limits<float>::quiet_NaN();
  Write("nan.npy", nan);
  r = RunComand("metrics" + text + " --motion " + path("nan.npy"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(path("nan.npy")), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("non-finite value (NaN or inf) at row 4, column 2"),
            std::string::npos)
      << r.output;
  // Fewer rows than one block of 32.
  const RowMatrix<float> short_rows = text_.topRows(31);
  Write("short.npy", short_rows);
  r = RunComand("metrics --text " + path("short.npy") + " --motion " +
                path("short.npy"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("needs at least 32 rows"), std::string::npos)
      << r.output;
  // Wrong rank and wrong dtype.
  WriteNpyF32(path("rank3.npy"), {10, 10, 16}, motion_.data());
  r = RunComand("metrics" + text + " --motion " + path("rank3.npy"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("expected embeddings of shape [N, D], got [10, 10, "
                          "16]"),
            std::string::npos)
      << r.output;
  const std::vector<int64_t> ints(100 * 16, 1);
  WriteNpyI64(path("int.npy"), {100, 16}, ints.data());
  r = RunComand("metrics" + text + " --motion " + path("int.npy"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("expected float32 or float64, got int64"),
            std::string::npos)
      << r.output;
  // Ground truth of another width.
  Write("gt8.npy", RandomNormal<float>(50, 8, 4));
  r = RunComand("metrics" + text + " --motion " + path("motion.npy") +
                " --gt " + path("gt8.npy"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(path("gt8.npy")), std::string::npos) << r.output;
  // Missing file.
  r = RunComand("metrics" + text + " --motion " + path("absent.npy"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("absent.npy"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace comand::eval
