#pragma once
// The stage interface of the pipeline graph (style.md §5, architecture.md §1,
// §4).
//
// A stage is constructed from validated options, declares the stages it reads
// from, and writes its outputs into its own folder of the work directory. The
// runner (pipeline/engine/runner.h) decides whether to run it, hashes its
// outputs and writes stage.json (content only) and timing.json (times).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/json_io.h"

namespace comand {

class CheckpointStore;

struct RunContext {
  std::filesystem::path work_dir;   // every stage's folder lives here
  std::filesystem::path stage_dir;  // work_dir / Name(): this stage's outputs
  std::string config_path;          // for messages
  const Config* config = nullptr;   // the merged config
  int num_threads = 1;              // resolved `threads` (never 0 here)
  uint64_t seed = 0;                // config `seed`
  std::string device = "cpu";       // config `device`
  // Checkpoints of a training stage, valid for the stage's current
  // parameters and inputs only (nullptr for stages without checkpoints).
  CheckpointStore* checkpoints = nullptr;

  // Folder of an upstream stage's outputs.
  std::filesystem::path InputDir(const std::string& stage) const {
    return work_dir / stage;
  }
};

struct StageReport {
  int64_t num_items = 0;    // items produced (motions, windows, ...)
  int64_t num_skipped = 0;  // bad inputs skipped and counted
  // Output files written into stage_dir, relative to it. The runner hashes
  // them (stage.json "outputs"); downstream stages depend on these hashes.
  std::vector<std::string> outputs;
  // Content figures for stage.json "summary" (no timings: they break hashes).
  Json summary = Json::object();
  // Extra timing figures for timing.json (e.g. "seconds_per_step").
  Json timing = Json::object();
};

class Stage {
 public:
  virtual ~Stage() = default;
  // Config section, folder name and log tag.
  virtual const char* Name() const = 0;
  // The resolved options (defaults included) that determine the outputs;
  // their canonical JSON is the stage's parameter hash.
  virtual Json Params() const = 0;
  // Bump when the stage's algorithm changes: a changed version makes the
  // stage stale.
  virtual std::string CodeVersion() const = 0;
  // Whether the stage keeps training checkpoints (RunContext::checkpoints).
  virtual bool UsesCheckpoints() const { return false; }
  // Resident memory (bytes) the stage needs at its peak, estimated from its
  // inputs in `context` before it runs (formulas in
  // pipeline/engine/memory_estimate.h); 0: unknown. The runner refuses to start
  // a stage whose estimate exceeds the config's `memory_limit_mb`.
  virtual int64_t EstimateMemoryBytes(const RunContext& context) const {
    (void)context;
    return 0;
  }
  // Runs the stage. May throw InputError; never exits.
  virtual StageReport Run(const RunContext& context) = 0;
};

}  // namespace comand
