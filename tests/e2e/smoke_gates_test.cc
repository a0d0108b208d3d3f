// Continuous evaluation (issues #7, #8): configs/smoke.yaml runs the whole
// graph (generation, IK and the Table 3 rows included) to the report, whose
// metric gates (configs/gates/smoke.yaml) pass; a gate that cannot hold fails
// the run naming the metric, the gate and the value; every run appends a line
// to the work directory's history.

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {

std::string Source(const std::string& relative) {
  return testing::SourceDir() + "/" + relative;
}

int HistoryLines(const std::string& work) {
  std::ifstream in(work + "/history.jsonl");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    EXPECT_TRUE(Json::parse(line).contains("gates")) << line;
    ++n;
  }
  return n;
}

TEST(SmokeGates, WholeGraphPassesItsGatesAndFailsABrokenOne) {
  const std::string work = testing::TestDir();
  const std::string base = "-q run " + Source("configs/smoke.yaml") +
                           " --workdir " + work + " --until report";
  const auto ok = testing::RunComand(
      base + " --set report.gates=" + Source("configs/gates/smoke.yaml"));
  ASSERT_EQ(ok.status, 0) << ok.output;

  const Json metrics = ReadJson(work + "/evaluate/metrics.json");
  EXPECT_EQ(metrics["replications"], 20);
  for (const char* key : {"pool",
                          "diversity_times",
                          "crops_per_item",
                          "n_items",
                          "embedding_size"})
    EXPECT_TRUE(metrics["protocol"].contains(key)) << key;
  const Json& real = metrics["real"];
  for (const char* key : {"r_precision",
                          "r_precision_ci",
                          "fid",
                          "fid_ci",
                          "diversity",
                          "diversity_ci",
                          "matching_score",
                          "matching_score_ci"})
    EXPECT_TRUE(real.contains(key)) << key;
  EXPECT_FALSE(real.contains("multimodality"));
  // Far above chance (3 / pool) and the Real FID of two passes near 0.
  const double pool = metrics["protocol"]["pool"].get<double>();
  EXPECT_GT(real["r_precision"][2].get<double>(), 2.0 * 3.0 / pool);
  EXPECT_LT(real["fid"].get<double>(), 0.1);
  const Json report = ReadJson(work + "/report/report.json");
  EXPECT_TRUE(report["passed"].get<bool>());
  EXPECT_EQ(report["gates"].size(), 10u);
  // The generated rows: above chance, matched with a multimodality from
  // stochastic matching, plain deterministic.
  for (const char* method : {"comand", "comand_matched"}) {
    const Json& row = metrics[method];
    EXPECT_GT(row["r_precision"][2].get<double>(), 2.0 * 3.0 / pool) << method;
    EXPECT_TRUE(row.contains("multimodality")) << method;
  }
  EXPECT_TRUE(metrics["comand"]["deterministic"].get<bool>());
  EXPECT_GT(metrics["comand_matched"]["multimodality"].get<double>(), 0.0);
  const std::string table = ReadFile(work + "/evaluate/table3.md");
  EXPECT_NE(table.find("| Real (this run) |"), std::string::npos) << table;
  EXPECT_EQ(HistoryLines(work), 1);

  // Multi-action scoring: both settings of 100 sequences, every figure in
  // range, the table in evaluate/ and report/.
  const Json ma = ReadJson(work + "/evaluate/multiaction.json");
  ASSERT_FALSE(ma.contains("skipped")) << ma.dump();
  ASSERT_EQ(ma["settings"].size(), 2u);
  EXPECT_GE(ma["actions"].size(), 3u);
  for (const Json& setting : ma["settings"]) {
    EXPECT_EQ(setting["sequences"], 100);
    const int n = setting["actions_per_sequence"].get<int>();
    for (const char* method : {"comand", "crossfade"}) {
      const Json& row = setting[method];
      EXPECT_EQ(row["segments"], 100 * n) << method;
      for (const char* key : {"segment_accuracy", "sequence_accuracy"}) {
        EXPECT_GE(row[key].get<double>(), 0.0) << method << key;
        EXPECT_LE(row[key].get<double>(), 1.0) << method << key;
      }
      EXPECT_GT(row["transition_jerk"].get<double>(), 0.0) << method;
      EXPECT_GE(row["foot_skating"].get<double>(), 0.0) << method;
    }
  }
  EXPECT_TRUE(report.contains("multiaction"));
  const std::string ma_table = ReadFile(work + "/report/multiaction.md");
  EXPECT_NE(ma_table.find("| 3 | crossfade |"), std::string::npos) << ma_table;

  // An impossible floor: only `report` reruns, and the run fails with the
  // metric, the gate and the value.
  const std::string broken = work + "/broken_gates.yaml";
  std::ofstream(broken) << "- name: real_r3_impossible\n"
                           "  metric: evaluate/real/r_precision/2\n"
                           "  min: 1.5\n";
  const auto bad = testing::RunComand(base + " --set report.gates=" + broken);
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("real_r3_impossible"), std::string::npos)
      << bad.output;
  EXPECT_NE(bad.output.find("below the floor 1.5"), std::string::npos)
      << bad.output;
  EXPECT_EQ(HistoryLines(work), 2);
}

}  // namespace
}  // namespace comand
