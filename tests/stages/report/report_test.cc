// The report stage: Table 3 from metrics.json with the published rows kept
// apart, Table 1 copied from the clusters stage, metric gates that fail the
// run naming the metric, the gate and the value, and the history log.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"
#include "stages/evaluate/table3.h"
#include "stages/report/gates.h"
#include "stages/report/report_stage.h"
#include "tests/testing/test_util.h"

namespace comand::report {
namespace {
namespace fs = std::filesystem;

Json Metrics() {
  Json row = {{"r_precision", {0.25, 0.4, 0.55}},
              {"r_precision_ci", {0.01, 0.02, 0.03}},
              {"fid", 1.5},
              {"fid_ci", 0.1},
              {"diversity", 4.0},
              {"diversity_ci", 0.2},
              {"matching_score", 3.25},
              {"matching_score_ci", 0.05}};
  Json gen = row;
  gen["multimodality"] = 0.0;
  gen["multimodality_ci"] = 0.0;
  gen["deterministic"] = true;
  return {{"replications", 20},
          {"protocol",
           {{"pool", 8},
            {"diversity_times", 40},
            {"crops_per_item", 1},
            {"n_items", 80},
            {"embedding_size", 32}}},
          {"real", row},
          {"comand", gen}};
}

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

struct Fixture {
  fs::path work;
  fs::path gates;
};

Fixture MakeWork(const std::string& gates_yaml) {
  Fixture f;
  f.work = testing::TestDir();
  fs::create_directories(f.work / "evaluate");
  WriteJson((f.work / "evaluate" / "metrics.json").string(), Metrics());
  fs::create_directories(f.work / "clusters");
  WriteJson((f.work / "clusters" / "report.json").string(),
            {{"k", 12}, {"n_windows", 300}, {"nmi", 0.5}});
  Write(f.work / "clusters" / "report.md", "# Table 1\n| id | name |\n");
  fs::create_directories(f.work / "evaluator");
  WriteJson((f.work / "evaluator" / "train.json").string(),
            {{"best_val_loss", 0.8}});
  f.gates = f.work / "gates.yaml";
  Write(f.gates, gates_yaml);
  fs::create_directories(f.work / "report");
  return f;
}

StageReport RunReport(const Fixture& f) {
  const Config config = Config::FromString(
      "test.yaml", "report:\n  gates: " + f.gates.string() + "\n");
  RunContext ctx;
  ctx.work_dir = f.work;
  ctx.stage_dir = f.work / "report";
  ctx.config = &config;
  return stage::report::Run(ctx);
}

TEST(Table3, OursAndPublishedAreSeparateTables) {
  const std::string md = FormatTable3(Metrics(), "metrics.json");
  const size_t ours = md.find("## This run");
  const size_t published = md.find("## Published");
  ASSERT_NE(ours, std::string::npos);
  ASSERT_NE(published, std::string::npos);
  // Our rows sit before the published heading, the paper's after it.
  EXPECT_LT(
      md.find(
          "| Real (this run) | 0.250 ± 0.010 | 0.400 ± 0.020 | 0.550 ± 0.030"),
      published);
  EXPECT_LT(md.find("| COMAND (this run) |"), published);
  EXPECT_NE(md.find("0.000 ± 0.000 (deterministic)"), std::string::npos);
  EXPECT_GT(md.find("| COMAND (paper) | – | – | 0.710 | 1.156"), published);
  EXPECT_GT(md.find("| Real (T2M paper) | 0.511 ± 0.003"), published);
  EXPECT_NE(md.find("pool 8 (chance top-3 = 3/8)"), std::string::npos);
}

TEST(Table3, UnmeasuredMultimodalityIsSaid) {
  Json m = Metrics();
  m["comand_matched"] = m["comand"];
  m["comand_matched"].erase("deterministic");
  m["comand_matched"]["multimodality_measured"] = false;
  const std::string md = FormatTable3(m, "metrics.json");
  EXPECT_NE(md.find("| COMAND, after matching (this run) |"),
            std::string::npos);
  EXPECT_NE(md.find("| not measured |"), std::string::npos) << md;
}

TEST(Table3, MissingMetricIsNamed) {
  Json m = Metrics();
  m["real"].erase("fid");
  try {
    OurTable3Rows(m, "run/evaluate/metrics.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("real.fid"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("run/evaluate/metrics.json"),
              std::string::npos);
  }
}

TEST(Gates, PassingGatesWriteTablesAndHistory) {
  const Fixture f = MakeWork(
      "- name: real_r3\n  metric: evaluate/real/r_precision/2\n  min: 0.5\n"
      "- name: real_fid\n  metric: evaluate/real/fid\n  max: 2.0\n"
      "- name: evaluator_loss\n  metric: evaluator/best_val_loss\n"
      "  max: 1.0\n");
  const StageReport r = RunReport(f);
  EXPECT_EQ(r.num_items, 3);
  const Json out = ReadJson((f.work / "report" / "report.json").string());
  EXPECT_TRUE(out["passed"].get<bool>());
  ASSERT_EQ(out["gates"].size(), 3u);
  EXPECT_DOUBLE_EQ(out["gates"][0]["value"].get<double>(), 0.55);
  EXPECT_EQ(out["clusters"]["k"], 12);
  EXPECT_EQ(ReadFile((f.work / "report" / "table1.md").string()),
            "# Table 1\n| id | name |\n");
  EXPECT_NE(ReadFile((f.work / "report" / "table3.md").string())
                .find("| Real (this run)"),
            std::string::npos);
  RunReport(f);  // a second run appends a second history line
  std::ifstream history(f.work / "history.jsonl");
  std::string line;
  int lines = 0;
  while (std::getline(history, line)) {
    const Json j = Json::parse(line);
    EXPECT_TRUE(j["passed"].get<bool>());
    EXPECT_DOUBLE_EQ(j["gates"]["real_fid"].get<double>(), 1.5);
    ++lines;
  }
  EXPECT_EQ(lines, 2);
}

TEST(ReportStage, CarriesTheClustersTable1AndItsPictures) {
  const Fixture f = MakeWork("[]\n");
  Write(f.work / "clusters" / "table1.md",
        "# Table 1\n| 0 | walk | ![cluster 0](pictures/cluster_00.png) |\n");
  Write(f.work / "clusters" / "pictures" / "cluster_00.png", "png 0");
  Write(f.work / "clusters" / "pictures" / "cluster_01.png", "png 1");
  const StageReport r = RunReport(f);
  EXPECT_EQ(ReadFile((f.work / "report" / "clusters_table1.md").string()),
            ReadFile((f.work / "clusters" / "table1.md").string()));
  EXPECT_EQ(
      ReadFile((f.work / "report" / "pictures" / "cluster_01.png").string()),
      "png 1");
  for (const char* out : {"clusters_table1.md",
                          "pictures/cluster_00.png",
                          "pictures/cluster_01.png"}) {
    EXPECT_NE(std::find(r.outputs.begin(), r.outputs.end(), out),
              r.outputs.end())
        << out;
  }
  // The cluster table and ablation stay in table1.md.
  EXPECT_EQ(ReadFile((f.work / "report" / "table1.md").string()),
            "# Table 1\n| id | name |\n");
}

TEST(Gates, FailingGateNamesMetricGateAndValue) {
  const Fixture f = MakeWork(
      "- name: real_r3\n  metric: evaluate/real/r_precision/2\n  min: 0.6\n"
      "- name: real_fid\n  metric: evaluate/real/fid\n  max: 2.0\n");
  try {
    RunReport(f);
    FAIL() << "a failing gate did not fail the stage";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("real_r3"), std::string::npos) << what;
    EXPECT_NE(what.find("0.55"), std::string::npos) << what;
    EXPECT_NE(what.find("below the floor 0.6"), std::string::npos) << what;
    EXPECT_EQ(what.find("real_fid"), std::string::npos) << what;
  }
  // The failed run is still logged.
  const Json line = Json::parse(ReadFile((f.work / "history.jsonl").string()));
  EXPECT_FALSE(line["passed"].get<bool>());
}

TEST(Gates, MissingMetricFailsTheGate) {
  Gate g;
  g.name = "x";
  g.stage = "evaluate";
  g.file = "metrics.json";
  g.pointer = "/comand_matched/fid";
  g.max = 1.0;
  const GateResult r = CheckGate(g, Metrics());
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.message.find("no such number"), std::string::npos);
}

TEST(Gates, BadFilesAreRejectedWithTheEntry) {
  const std::string dir = testing::TestDir();
  const auto expect_error = [&](const std::string& yaml,
                                const std::string& needle) {
    const std::string path = dir + "/g.yaml";
    Write(path, yaml);
    try {
      ReadGates(path);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    }
  };
  expect_error("- metric: evaluate/real/fid\n", "needs min or max");
  expect_error("- metric: fid\n  max: 1\n", "not STAGE/POINTER");
  expect_error("- metric: evaluate/real/fid\n  maxx: 1\n",
               "unknown key 'maxx'");
  expect_error("- metric: evaluate/real/fid\n  min: 2\n  max: 1\n",
               "min is above max");
  expect_error("- metric: evaluate/real/fid\n  max: high\n", "bad value");
  expect_error("metric: x\n", "YAML list");
}

}  // namespace
}  // namespace comand::report
