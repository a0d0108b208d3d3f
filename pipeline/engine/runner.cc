#include "pipeline/engine/runner.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <set>
#include <sstream>

#include <glog/logging.h>
#include <sys/statvfs.h>

#include "pipeline/core/checkpoint.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/logging.h"
#include "pipeline/core/parallel.h"
#include "pipeline/engine/memory_estimate.h"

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

// Megabytes (MiB) for messages and timing.json: "12.3".
double RoundMb(int64_t bytes) {
  return std::round(10.0 * static_cast<double>(bytes) / memory::kMiB) / 10.0;
}
std::string Mb(int64_t bytes) {
  std::ostringstream s;
  s << RoundMb(bytes);
  return s.str();
}

// Creates a stage's folder and makes it incomplete: removes its stage.json
// and every temporary file a killed run left in it or its subfolders.
void PrepareStageDir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(dir.string(),
                     "",
                     "cannot create stage folder: " +
                         (ec ? ec.message() : std::string("not a folder")));
  // Only an existing record: on a read-only file system unlink() fails
  // even for a missing file.
  const fs::path record = dir / "stage.json";
  if (fs::exists(record, ec)) {
    fs::remove(record, ec);
    if (ec)
      throw InputError(record.string(),
                       "",
                       "cannot remove the previous record: " + ec.message());
  }
  RemoveTempFiles(dir.string(), /*recursive=*/true);
}

// The error of a failed stage, after removing the temporary files it left
// (a write that failed on a full disk cannot always remove its own). When
// the stage's file system is full, the message says so.
InputError StageFailure(const fs::path& dir, const InputError& e) {
  std::string problem = e.problem();
  struct statvfs fs_stats;
  if (statvfs(dir.c_str(), &fs_stats) == 0) {
    const uint64_t free_bytes =
        static_cast<uint64_t>(fs_stats.f_bavail) * fs_stats.f_frsize;
    if (free_bytes < static_cast<uint64_t>(memory::kMiB))
      problem += "; the file system of " + dir.string() + " is full (" +
                 std::to_string(free_bytes / 1024) + " KB free)";
  }
  RemoveTempFiles(dir.string(), /*recursive=*/true);
  return InputError(e.source(), e.field(), problem);
}

// A backstop while a stage runs: an exception that reaches std::terminate
// ends the process with a one-line message naming the stage folder, after
// removing the stage's temporary files, and exit status 1 instead of
// SIGABRT. libtorch 1.13's PyTorchStreamWriter (torch::save to a file)
// throws from its destructor when a write fails, on a full disk for one,
// which terminates the process from inside the stage.
class TerminateGuard {
 public:
  explicit TerminateGuard(const fs::path& dir) {
    dir_ = dir;
    previous_ = std::set_terminate(&TerminateGuard::Handler);
  }
  ~TerminateGuard() { std::set_terminate(previous_); }
  TerminateGuard(const TerminateGuard&) = delete;
  TerminateGuard& operator=(const TerminateGuard&) = delete;

 private:
  [[noreturn]] static void Handler() {
    const int saved_errno = errno;  // the failed write's, when it was one
    std::string what = "unknown exception";
    if (const std::exception_ptr e = std::current_exception()) {
      try {
        std::rethrow_exception(e);
      } catch (const std::exception& x) {
        what = x.what();
      } catch (...) {
      }
    }
    what = what.substr(0, what.find('\n'));  // c10 appends a backtrace
    std::string problem = "the stage ended abnormally";
    if (saved_errno == ENOSPC || saved_errno == EFBIG ||
        saved_errno == EDQUOT || saved_errno == EROFS ||
        saved_errno == EACCES || saved_errno == EIO)
      problem += std::string(": ") + std::strerror(saved_errno);
    problem += " (" + what + ")";
    LOG(ERROR)
        << StageFailure(dir_, InputError(dir_.string(), "", problem)).what();
    std::_Exit(EXIT_FAILURE);
  }
  static fs::path dir_;
  static std::terminate_handler previous_;
};
fs::path TerminateGuard::dir_;
std::terminate_handler TerminateGuard::previous_ = nullptr;

// Runs the stage; a failed stage leaves no temporary file (StageFailure).
StageReport RunGuarded(Stage* stage, const RunContext& ctx) {
  try {
    const TerminateGuard guard(ctx.stage_dir);
    return stage->Run(ctx);
  } catch (const InputError& e) {
    throw StageFailure(ctx.stage_dir, e);
  } catch (...) {
    RemoveTempFiles(ctx.stage_dir.string(), /*recursive=*/true);
    throw;
  }
}

// timing.json's memory keys: `peak_rss_mb` (VmHWM after the stage; null
// when unknown), `peak_rss_scope` ("stage": VmHWM was reset when the stage
// started; "process": the kernel refused, so it is the process's peak so
// far) and `memory_estimate_mb` (what the stage was expected to add,
// pipeline/engine/memory_estimate.h; null when unknown).
void AddMemoryTiming(int64_t peak,
                     bool stage_peak,
                     int64_t estimate,
                     Json* timing) {
  (*timing)["peak_rss_mb"] = peak >= 0 ? Json(RoundMb(peak)) : Json(nullptr);
  (*timing)["peak_rss_scope"] = stage_peak ? "stage" : "process";
  (*timing)["memory_estimate_mb"] =
      estimate > 0 ? Json(RoundMb(estimate)) : Json(nullptr);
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
    CHECK(e.factory) << "stage " << e.name << " has no factory";
    sections.push_back(e.name);
    stages_.push_back(e.factory(config_));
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
  for (size_t i = 0; i < entries.size(); ++i)
    out.push_back(Check(entries[i], *stages_[i], out));
  return out;
}

RunContext Runner::Context(const StageEntry& entry) const {
  RunContext ctx;
  ctx.work_dir = options_.work_dir;
  ctx.stage_dir = options_.work_dir / entry.name;
  ctx.config_path = config_.path();
  ctx.config = &config_;
  ctx.num_threads = EffectiveThreads(config_.global().threads);
  ctx.seed = config_.global().seed;
  ctx.device = config_.global().device;
  return ctx;
}

int64_t Runner::CheckMemoryEstimate(const StageEntry& entry,
                                    const Stage& stage,
                                    const RunContext& ctx) const {
  const int64_t estimate = std::max<int64_t>(stage.EstimateMemoryBytes(ctx), 0);
  const int64_t limit_mb = config_.global().memory_limit_mb;
  // An unknown estimate (0) is not refused: the peak is checked after.
  if (limit_mb <= 0 || estimate == 0) return estimate;
  const int64_t resident = std::max<int64_t>(CurrentRssBytes(), 0);
  if (estimate + resident <= limit_mb * memory::kMiB) return estimate;
  throw InputError(
      config_.Root().SourceOf("memory_limit_mb"),
      "memory_limit_mb",
      "stage " + entry.name + " needs an estimated " + Mb(estimate) +
          " MB on top of the " + Mb(resident) +
          " MB already resident, more than the limit of " +
          std::to_string(limit_mb) +
          " MB; not started, nothing written (raise memory_limit_mb or "
          "shrink the stage's inputs)");
}

void Runner::RunStage(const StageEntry& entry, Stage* stage) {
  RunContext ctx = Context(entry);
  const fs::path& dir = ctx.stage_dir;
  // Before anything is written.
  const int64_t estimate = CheckMemoryEstimate(entry, *stage, ctx);
  PrepareStageDir(dir);

  Json inputs = Json::object();
  for (const auto& in : entry.inputs)
    inputs[in] = StageContentHash(options_.work_dir / in);
  const std::string params_hash = ParamsHash(*stage, config_);
  std::unique_ptr<CheckpointStore> checkpoints;
  if (stage->UsesCheckpoints()) {
    const std::string key =
        Sha256Hex(params_hash + CanonicalJson(inputs) + stage->CodeVersion() +
                  std::to_string(ctx.num_threads));
    checkpoints = std::make_unique<CheckpointStore>(dir / "checkpoints", key);
    ctx.checkpoints = checkpoints.get();
  }

  LOG(INFO) << "=== " << entry.name << " ===";
  const bool stage_peak = ResetPeakRss();
  const auto started = std::chrono::system_clock::now();
  const auto t0 = std::chrono::steady_clock::now();
  const StageReport report = RunGuarded(stage, ctx);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  const int64_t peak = PeakRssBytes();
  CheckPeakRss(entry.name, stage_peak ? peak : CurrentRssBytes());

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
  AddMemoryTiming(peak, stage_peak, estimate, &timing);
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
            << report.num_skipped << " skipped, " << FormatDuration(seconds)
            << ", peak RSS " << (peak >= 0 ? Mb(peak) : std::string("?"))
            << " MB";
}

void Runner::CheckPeakRss(const std::string& name, int64_t peak) const {
  const int64_t limit_mb = config_.global().memory_limit_mb;
  if (limit_mb <= 0 || peak <= limit_mb * memory::kMiB) return;
  // The stage stays incomplete (no stage.json): the next run redoes it.
  throw InputError(config_.Root().SourceOf("memory_limit_mb"),
                   "memory_limit_mb",
                   "stage " + name + " used " + Mb(peak) +
                       " MB of resident memory at its peak, more than the "
                       "limit of " +
                       std::to_string(limit_mb) +
                       " MB; the stage is not marked complete");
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
  for (size_t i = 0; i < entries.size(); ++i) {
    const StageEntry& e = entries[i];
    if (!selected.count(e.name)) continue;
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
