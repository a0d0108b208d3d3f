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
#include "pipeline/core/options.h"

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

// The one declaration of a stage (style.md §2). Each stage folder
// stages/NAME/ has a torch-free header NAME_stage.h declaring, in namespace
// comand::stage::NAME,
//   StageSpec Spec();                          // this declaration
//   StageReport Run(const RunContext& context);  // the stage body
// where a torch stage defines Run() in its torch/ target, which only the
// plugin links. The stage table (pipeline/engine/stage_table.h) is generated
// from the one list of stage folders in stages/CMakeLists.txt; the registry,
// the plugin dispatch and the memory check all read these declarations.
struct StageSpec {
  const char* name = "";            // folder, config section and log tag
  std::vector<std::string> inputs;  // upstream stages whose outputs it reads
  // The resolved options (defaults included) that determine the outputs,
  // read from and checked against the stage's config section (throws
  // InputError naming the file and key); their canonical JSON is the
  // stage's parameter hash. Required.
  Json (*params)(const Config& config) = nullptr;
  // Resident memory (bytes) the stage adds at its peak, estimated from its
  // inputs in `context` before it runs (formulas in
  // pipeline/engine/memory_estimate.h). The engine adds libtorch's own
  // footprint for a torch stage. Required: a stage without one is refused at
  // start-up (Registry).
  int64_t (*memory)(const RunContext& context) = nullptr;
  // Whether the stage keeps training checkpoints under `config`
  // (RunContext::checkpoints); null: never.
  bool (*checkpoints)(const Config& config) = nullptr;
  // The documentation rows of the stage's config keys (`comand config`,
  // docs/config.md), from its option field list (pipeline/core/options.h);
  // NoOptionDocs for a stage without keys of its own. Required: a stage
  // without one is refused at start-up (Registry).
  std::vector<OptionDoc> (*docs)() = nullptr;
};

// Defines stage::NAME::Run() (declared in stages/NAME/NAME_stage.h) as a
// call of `body`, a function StageReport(const RunContext&): the entry of a
// torch stage, in its torch/ target, whose body lives in another namespace.
#define COMAND_STAGE_RUN(NAME, body)                                   \
  namespace comand::stage::NAME {                                      \
  StageReport Run(const RunContext& context) { return body(context); } \
  }

// What the runner runs: a stage bound to one config (built by the registry
// from a StageSpec, or by tests directly).
class Stage {
 public:
  virtual ~Stage() = default;
  // Config section, folder name and log tag.
  virtual const char* Name() const = 0;
  // The resolved options (defaults included) that determine the outputs;
  // their canonical JSON is the stage's parameter hash.
  virtual Json Params() const = 0;
  // A digest of the sources the stage is built from (generated at build
  // time, pipeline/engine/stage_table.h): a changed version makes the stage
  // stale.
  virtual std::string CodeVersion() const = 0;
  // Whether the stage keeps training checkpoints (RunContext::checkpoints).
  virtual bool UsesCheckpoints() const { return false; }
  // Resident memory (bytes) the stage needs at its peak, estimated from its
  // inputs in `context` before it runs; 0: unknown (test stages only). The
  // runner refuses to start a stage whose estimate exceeds the config's
  // `memory_limit_mb`.
  virtual int64_t EstimateMemoryBytes(const RunContext& context) const {
    (void)context;
    return 0;
  }
  // Runs the stage. May throw InputError; never exits.
  virtual StageReport Run(const RunContext& context) = 0;
};

}  // namespace comand
