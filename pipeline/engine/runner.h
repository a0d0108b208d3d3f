#pragma once
// Runs the stage graph with caching (architecture.md §2, §4).
//
// A stage is reused when its stage.json records the same parameter hash,
// code version and input hashes as now and every output still has its
// recorded SHA-256. Otherwise it runs: stage.json is removed first, outputs
// are written under temporary names and renamed, and stage.json is written
// last, so a run killed at any point leaves either a complete stage or one
// that the next run redoes.
//
// A stage's content hash (what its users record in "inputs") is the SHA-256
// of its outputs map, so a stage rerun with identical outputs leaves its
// users up to date.
//
// Resources: the runner resets the process's peak RSS when a stage starts
// and records the stage's peak as `peak_rss_mb` in its timing.json (and in
// its end log line). With the top-level `memory_limit_mb` set, a stage whose
// estimated memory (pipeline/engine/memory_estimate.h) plus the resident memory
// exceeds the limit is refused before its folder is created, and a stage
// whose peak RSS exceeded it fails without being marked complete. No
// RLIMIT_AS is set: libtorch and OpenMP reserve large virtual ranges.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/engine/registry.h"

namespace comand {

struct RunOptions {
  std::filesystem::path work_dir;  // default: runs/<config name>
  std::string until;  // last stage to run (and its inputs); empty: all
  std::vector<std::string> force;  // stages to rerun; "all" = every stage
};

enum class StageState { kDone, kStale, kMissing };

struct StageStatus {
  std::string name;
  StageState state = StageState::kMissing;
  std::string reason;  // why stale
};

// Summary of one `comand run`.
struct RunSummary {
  std::vector<std::string> ran, reused;
};

class Runner {
 public:
  Runner(const Registry& registry, const Config& config, RunOptions options);

  // Runs the graph up to options.until. Throws InputError on bad input and
  // rethrows a stage's error (that stage stays incomplete).
  RunSummary Run();
  // One status per stage of the graph, in graph order.
  std::vector<StageStatus> Status() const;
  const std::filesystem::path& work_dir() const { return options_.work_dir; }

 private:
  struct Snapshot;
  StageStatus Check(const StageEntry& entry,
                    const Stage& stage,
                    const std::vector<StageStatus>& upstream) const;
  void RunStage(const StageEntry& entry, Stage* stage);
  // The context of a stage (its folder is not created here).
  RunContext Context(const StageEntry& entry) const;
  // The stage's memory estimate in bytes (Stage::EstimateMemoryBytes: its
  // StageSpec::memory, plus libtorch's footprint for the first torch stage;
  // 0: unknown, test stages only). With `memory_limit_mb` set, throws
  // InputError naming the stage, the estimate, the RSS already resident and
  // the limit when estimate + resident exceed the limit.
  int64_t CheckMemoryEstimate(const StageEntry& entry,
                              const Stage& stage,
                              const RunContext& ctx) const;
  // With `memory_limit_mb` set: throws InputError when the stage's peak RSS
  // exceeded it (the stage is then left incomplete).
  void CheckPeakRss(const std::string& name, int64_t peak_bytes) const;

  const Registry& registry_;
  const Config& config_;
  RunOptions options_;
  std::vector<std::unique_ptr<Stage>> stages_;  // parallel to registry entries
};

// "ingest done", "windows stale: parameters changed", "pae missing" (the
// exact line format of architecture.md §4).
std::string FormatStatus(const StageStatus& status);

// Content hash of a completed stage folder (SHA-256 of its outputs map), or
// "" when the stage has no valid stage.json.
std::string StageContentHash(const std::filesystem::path& stage_dir);

}  // namespace comand
