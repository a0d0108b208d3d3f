#include "stages/report/report_stage.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/sha256.h"
#include "pipeline/engine/memory_estimate.h"
#include "stages/evaluate/multiaction_table.h"
#include "stages/evaluate/table3.h"
#include "stages/report/gates.h"
#include "stages/report/report_options.h"

namespace comand::report {
namespace fs = std::filesystem;
namespace {

std::string UtcNow() {
  const std::time_t now =
      std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

Json Headline(const Json& metrics) {
  Json rows = Json::object();
  for (const auto& [key, row] : metrics.items()) {
    if (!row.is_object() || !row.contains("r_precision")) continue;
    Json h = Json::object();
    for (const char* k : {"r_precision",
                          "fid",
                          "diversity",
                          "matching_score",
                          "multimodality"}) {
      if (row.contains(k)) h[k] = row[k];
    }
    rows[key] = h;
  }
  return rows;
}

Json ClustersSummary(const Json& c) {
  Json s = Json::object();
  for (const char* k : {"k",
                        "n_windows",
                        "inertia",
                        "label",
                        "nmi",
                        "ari",
                        "purity",
                        "nmi_verb",
                        "ablation",
                        "score",
                        "fit",
                        "quality",
                        "n_outliers",
                        "name_quality"}) {
    if (c.contains(k)) s[k] = c[k];
  }
  return s;
}

// One run of the stage under its options.
class ReportRun {
 public:
  explicit ReportRun(const Config& config)
      : options_(ReadReportOptions(config.Section("report"))),
        config_path_(config.path()) {
    // A missing file fails the stage when it runs, not the whole config:
    // `status` and runs that stop earlier work from any directory.
    if (!options_.gates.empty() && fs::exists(options_.gates)) {
      gates_ = ReadGates(options_.gates);
      gates_hash_ = Sha256File(options_.gates);
    }
  }
  // The gates file's content (not its path) decides the outputs.
  Json Params() const { return {{"gates_sha256", gates_hash_}}; }
  StageReport Run(const RunContext& ctx);

 private:
  ReportOptions options_;
  std::string config_path_;
  std::vector<Gate> gates_;
  std::string gates_hash_;
};

// clusters_table1.md: the clusters stage's Table 1 (clusters/table1.md) with
// the pictures it links (clusters/pictures/ -> pictures/), when the
// clusters stage wrote one (older outputs have none).
void CopyClusterTable1(const RunContext& ctx, StageReport* report) {
  const fs::path clusters = ctx.InputDir("clusters");
  if (!fs::exists(clusters / "table1.md")) return;
  WriteFileAtomic((ctx.stage_dir / "clusters_table1.md").string(),
                  ReadFile((clusters / "table1.md").string()));
  report->outputs.push_back("clusters_table1.md");
  if (!fs::is_directory(clusters / "pictures")) return;
  std::vector<std::string> pictures;
  for (const auto& e : fs::directory_iterator(clusters / "pictures")) {
    if (e.is_regular_file() && e.path().extension() == ".png")
      pictures.push_back(e.path().filename().string());
  }
  std::sort(pictures.begin(), pictures.end());
  fs::remove_all(ctx.stage_dir / "pictures");  // this run's pictures only
  fs::create_directories(ctx.stage_dir / "pictures");
  for (const std::string& p : pictures) {
    WriteFileAtomic((ctx.stage_dir / "pictures" / p).string(),
                    ReadFile((clusters / "pictures" / p).string()));
    report->outputs.push_back("pictures/" + p);
  }
}

// Writes table3.md, table1.md, clusters_table1.md (with its pictures) and
// (when evaluate wrote one) multiaction.md;
// returns the multi-action scores (null when there are none).
Json WriteTables(const RunContext& ctx,
                 const Json& metrics,
                 const std::string& metrics_path,
                 StageReport* report) {
  WriteFileAtomic((ctx.stage_dir / "table3.md").string(),
                  FormatTable3(metrics, metrics_path));
  report->outputs.push_back("table3.md");
  const fs::path table1 = ctx.InputDir("clusters") / "report.md";
  WriteFileAtomic((ctx.stage_dir / "table1.md").string(),
                  ReadFile(table1.string()));
  report->outputs.push_back("table1.md");
  CopyClusterTable1(ctx, report);
  // Multi-action scoring (older evaluate outputs have none).
  const fs::path multiaction_path =
      ctx.InputDir("evaluate") / "multiaction.json";
  Json multiaction;
  if (fs::exists(multiaction_path)) {
    multiaction = ReadJson(multiaction_path.string());
    WriteFileAtomic((ctx.stage_dir / "multiaction.md").string(),
                    FormatMultiActionTable(multiaction));
    report->outputs.push_back("multiaction.md");
  }
  return multiaction;
}

// Checks each gate against its stage's report (a missing file fails it).
std::vector<GateResult> CheckGates(const RunContext& ctx,
                                   const std::vector<Gate>& gates) {
  std::vector<GateResult> results;
  for (const Gate& g : gates) {
    const fs::path file = ctx.InputDir(g.stage) / g.file;
    GateResult r;
    if (!fs::exists(file)) {
      r.gate = g;
      r.message = g.name + ": " + file.string() + " does not exist";
    } else {
      r = CheckGate(g, ReadJson(file.string()));
    }
    LOG(INFO) << "report: gate " << (r.passed ? "passed: " : "FAILED: ")
              << r.message;
    results.push_back(r);
  }
  return results;
}

// Appends one history line of this run to work_dir/history.jsonl (a log, not
// an output).
void AppendHistory(const RunContext& ctx,
                   const std::string& config_path,
                   bool passed,
                   const Json& metrics,
                   const Json& clusters,
                   const std::vector<GateResult>& results) {
  Json line = {{"finished", UtcNow()},
               {"config", config_path},
               {"passed", passed},
               {"rows", Headline(metrics)}};
  Json values = Json::object();
  for (const GateResult& r : results) values[r.gate.name] = r.value;
  line["gates"] = values;
  if (clusters.contains("nmi")) line["clusters_nmi"] = clusters["nmi"];
  std::ofstream history(ctx.work_dir / "history.jsonl", std::ios::app);
  history << line.dump() << "\n";
  if (!history)
    LOG(WARNING) << "report: cannot append to "
                 << (ctx.work_dir / "history.jsonl").string();
}

StageReport ReportRun::Run(const RunContext& ctx) {
  if (!options_.gates.empty() && gates_hash_.empty())
    throw InputError(options_.gates,
                     "report.gates",
                     "no such file (relative paths resolve against the "
                     "current directory)");
  const std::string metrics_path =
      (ctx.InputDir("evaluate") / "metrics.json").string();
  const Json metrics = ReadJson(metrics_path);
  const Json clusters =
      ReadJson((ctx.InputDir("clusters") / "report.json").string());

  StageReport report;
  const Json multiaction = WriteTables(ctx, metrics, metrics_path, &report);

  // Gates, each against its stage's report.
  const std::vector<GateResult> results = CheckGates(ctx, gates_);
  Json gates_json = Json::array();
  std::string failures;
  for (const GateResult& r : results) {
    if (!r.passed) failures += (failures.empty() ? "" : "; ") + r.message;
    gates_json.push_back(GateResultJson(r));
  }
  const bool passed = failures.empty();
  Json out = {{"table3", metrics},
              {"clusters", ClustersSummary(clusters)},
              {"gates", gates_json},
              {"passed", passed}};
  if (!multiaction.is_null()) out["multiaction"] = multiaction;
  WriteJson((ctx.stage_dir / "report.json").string(), out);
  report.outputs.push_back("report.json");

  AppendHistory(ctx, config_path_, passed, metrics, clusters, results);
  if (!passed) throw InputError(options_.gates, "gates", "failed: " + failures);
  report.num_items = static_cast<int64_t>(results.size());
  report.summary = {{"gates", static_cast<int64_t>(results.size())},
                    {"passed", passed}};
  return report;
}

}  // namespace

}  // namespace comand::report

namespace comand::stage::report {

namespace {

Json Params(const Config& c) { return ::comand::report::ReportRun(c).Params(); }

// Small JSON and Markdown files, each parsed once: a few times their size.
int64_t Memory(const RunContext& ctx) {
  int64_t bytes = 0;
  for (const char* f : {"evaluate/metrics.json",
                        "evaluate/multiaction.json",
                        "clusters/report.json",
                        "clusters/report.md",
                        "clusters/table1.md"})
    bytes += memory::FileBytes((ctx.work_dir / f).string());
  return 8 * bytes;
}

}  // namespace

StageSpec Spec() {
  return {"report",
          {"clusters", "evaluator", "evaluate"},
          Params,
          Memory,
          nullptr,
          ::comand::report::ReportOptionDocs};
}

StageReport Run(const RunContext& ctx) {
  return ::comand::report::ReportRun(*ctx.config).Run(ctx);
}

}  // namespace comand::stage::report
