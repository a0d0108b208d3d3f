#include "pipeline/runner.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <set>

#include <glog/logging.h>

#include "pipeline/core/checkpoint.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/logging.h"
#include "pipeline/core/parallel.h"

namespace comand {
namespace fs = std::filesystem;

namespace {

std::string ParamsHash(const Stage& stage, const Config& config) {
  // The seed is part of every stage's parameters.
  Json p = {{"params", stage.Params()}, {"seed", config.global().seed}};
  return Sha256Hex(CanonicalJson(p));
}

std::optional<Json> LoadStageJson(const fs::path& dir) {
  const fs::path file = dir / "stage.json";
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  try {
    return ReadJson(file.string());
  } catch (const InputError&) {
    return std::nullopt;
  }
}

std::string OutputsHash(const Json& outputs) {
  return Sha256Hex(CanonicalJson(outputs));
}

std::string IsoTime(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

std::string StageContentHash(const fs::path& stage_dir) {
  const auto j = LoadStageJson(stage_dir);
  if (!j || !j->contains("outputs")) return "";
  return OutputsHash((*j)["outputs"]);
}

std::string FormatStatus(const StageStatus& s) {
  switch (s.state) {
    case StageState::kDone:
      return s.name + " done";
    case StageState::kStale:
      return s.name + " stale: " + s.reason;
    case StageState::kMissing:
      return s.name + " missing";
  }
  return s.name;
}

Runner::Runner(const Registry& registry,
               const Config& config,
               RunOptions options)
    : registry_(registry), config_(config), options_(std::move(options)) {
  if (options_.work_dir.empty())
    options_.work_dir = fs::path("runs") / config_.name();
  // Validate every section up front: a typo fails before anything runs.
  std::vector<std::string> sections;
  for (const auto& e : registry_.entries()) {
    if (e.factory) {
      sections.push_back(e.name);
      stages_.push_back(e.factory(config_));
    } else {
      stages_.push_back(nullptr);
    }
  }
  config_.RejectUnknownSections(sections);
  for (const auto& f : options_.force) {
    if (f != "all" && registry_.Find(f) == nullptr)
      registry_.Closure("--force", f);
  }
  if (!options_.until.empty()) registry_.Closure("--until", options_.until);
}

StageStatus Runner::Check(const StageEntry& entry,
                          const Stage& stage,
                          const std::vector<StageStatus>& upstream) const {
  StageStatus s{entry.name, StageState::kMissing, ""};
  const fs::path dir = options_.work_dir / entry.name;
  const auto j = LoadStageJson(dir);
  if (!j) return s;
  s.state = StageState::kStale;
  if (j->value("params_hash", "") != ParamsHash(stage, config_)) {
    s.reason = "parameters changed";
    return s;
  }
  if (j->value("code_version", "") != stage.CodeVersion()) {
    s.reason = "code version changed (" + j->value("code_version", "?") +
               " -> " + stage.CodeVersion() + ")";
    return s;
  }
  const Json inputs = j->value("inputs", Json::object());
  for (const auto& in : entry.inputs) {
    const auto it = std::find_if(
        upstream.begin(), upstream.end(), [&](const StageStatus& u) {
          return u.name == in;
        });
    if (it != upstream.end() && it->state != StageState::kDone) {
      s.reason = "input " + in +
                 (it->state == StageState::kMissing ? " missing" : " stale");
      return s;
    }
    if (!inputs.contains(in) ||
        inputs[in] != StageContentHash(options_.work_dir / in)) {
      s.reason = "input " + in + " changed";
      return s;
    }
  }
  const Json outputs = j->value("outputs", Json::object());
  for (const auto& [file, hash] : outputs.items()) {
    const fs::path path = dir / file;
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      s.reason = "output " + file + " missing";
      return s;
    }
    if (Sha256File(path.string()) != hash.get<std::string>()) {
      s.reason = "output " + file + " modified";
      return s;
    }
  }
  s.state = StageState::kDone;
  return s;
}

std::vector<StageStatus> Runner::Status() const {
  std::vector<StageStatus> out;
  const auto& entries = registry_.entries();
  for (size_t i = 0; i < entries.size(); ++i) {
    if (!stages_[i]) {
      out.push_back({entries[i].name,
                     StageState::kMissing,
                     "not built yet: " + entries[i].planned});
      continue;
    }
    out.push_back(Check(entries[i], *stages_[i], out));
  }
  return out;
}

void Runner::RunStage(const StageEntry& entry, Stage* stage) {
  const fs::path dir = options_.work_dir / entry.name;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw InputError(
        dir.string(), "", "cannot create stage folder: " + ec.message());
  fs::remove(dir / "stage.json", ec);  // from here on the stage is incomplete
  RemoveTempFiles(dir.string());

  Json inputs = Json::object();
  for (const auto& in : entry.inputs)
    inputs[in] = StageContentHash(options_.work_dir / in);
  const std::string params_hash = ParamsHash(*stage, config_);

  RunContext ctx;
  ctx.work_dir = options_.work_dir;
  ctx.stage_dir = dir;
  ctx.config_path = config_.path();
  ctx.config = &config_;
  ctx.num_threads = EffectiveThreads(config_.global().threads);
  ctx.seed = config_.global().seed;
  ctx.device = config_.global().device;
  std::unique_ptr<CheckpointStore> checkpoints;
  if (stage->UsesCheckpoints()) {
    const std::string key =
        Sha256Hex(params_hash + CanonicalJson(inputs) + stage->CodeVersion() +
                  std::to_string(ctx.num_threads));
    checkpoints = std::make_unique<CheckpointStore>(dir / "checkpoints", key);
    ctx.checkpoints = checkpoints.get();
  }

  LOG(INFO) << "=== " << entry.name << " ===";
  const auto started = std::chrono::system_clock::now();
  const auto t0 = std::chrono::steady_clock::now();
  StageReport report = stage->Run(ctx);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();

  Json outputs = Json::object();
  for (const auto& file : report.outputs)
    outputs[file] = Sha256File((dir / file).string());
  Json summary = report.summary;
  summary["num_items"] = report.num_items;
  summary["num_skipped"] = report.num_skipped;

  Json timing = report.timing;
  timing["started"] = IsoTime(started);
  timing["finished"] = IsoTime(std::chrono::system_clock::now());
  timing["seconds"] = seconds;
  timing["threads"] = ctx.num_threads;
  WriteJson((dir / "timing.json").string(), timing);

  const Json record = {{"stage", entry.name},
                       {"params_hash", params_hash},
                       {"inputs", inputs},
                       {"outputs", outputs},
                       {"code_version", stage->CodeVersion()},
                       {"summary", summary}};
  WriteJson((dir / "stage.json").string(),
            record);  // last: marks the stage complete
  if (checkpoints) checkpoints->Clear();
  LOG(INFO) << entry.name << ": " << report.num_items << " items, "
            << report.num_skipped << " skipped, " << FormatDuration(seconds);
}

RunSummary Runner::Run() {
  std::set<std::string> selected;
  const auto& entries = registry_.entries();
  if (options_.until.empty()) {
    for (const auto& e : entries) selected.insert(e.name);
  } else {
    for (const auto& n : registry_.Closure("--until", options_.until))
      selected.insert(n);
  }
  const bool force_all =
      std::find(options_.force.begin(), options_.force.end(), "all") !=
      options_.force.end();
  RunSummary summary;
  std::vector<StageStatus> statuses;
  std::set<std::string>
      unavailable;  // not built, or depends on one that is not
  for (size_t i = 0; i < entries.size(); ++i) {
    const StageEntry& e = entries[i];
    if (!selected.count(e.name)) continue;
    bool blocked = !stages_[i];
    for (const auto& in : e.inputs)
      blocked = blocked || unavailable.count(in) > 0;
    if (blocked) {
      unavailable.insert(e.name);
      summary.not_built.push_back(e.name);
      statuses.push_back({e.name, StageState::kMissing, "not built"});
      continue;
    }
    const bool forced = force_all || std::find(options_.force.begin(),
                                               options_.force.end(),
                                               e.name) != options_.force.end();
    const StageStatus s = Check(e, *stages_[i], statuses);
    if (!forced && s.state == StageState::kDone) {
      LOG(INFO) << e.name << ": up to date, reused";
      summary.reused.push_back(e.name);
      statuses.push_back(s);
      continue;
    }
    if (!forced && s.state == StageState::kStale)
      LOG(INFO) << e.name << ": stale (" << s.reason << "), running";
    RunStage(e, stages_[i].get());
    summary.ran.push_back(e.name);
    statuses.push_back({e.name, StageState::kDone, ""});
  }
  return summary;
}

}  // namespace comand
