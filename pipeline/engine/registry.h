#pragma once
// The stage graph of architecture.md §1 as a plain table (style.md §5: no
// static self-registration). Each entry names its inputs and a factory that
// builds the stage from the config, validating its section. Stages that
// this build does not contain yet have no factory: `comand run` reports them
// and `comand status` shows them as missing.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/engine/stage.h"

namespace comand {

struct StageEntry {
  std::string name;                 // "ingest", "windows", ...
  std::vector<std::string> inputs;  // upstream stages whose outputs it reads
  bool torch = false;               // built by the on-demand torch plugin
  std::string planned;              // where a missing stage is being built
  // Builds the stage from its config section; null when not built yet.
  std::function<std::unique_ptr<Stage>(const Config&)> factory;
};

class Registry {
 public:
  // Entries must be in a topological order (inputs before users).
  explicit Registry(std::vector<StageEntry> entries);
  const std::vector<StageEntry>& entries() const { return entries_; }
  // nullptr when unknown.
  const StageEntry* Find(const std::string& name) const;
  // `name` and everything it needs, in graph order. Throws InputError on an
  // unknown name (listing the known ones); `source` names the flag.
  std::vector<std::string> Closure(const std::string& source,
                                   const std::string& name) const;
  std::vector<std::string> Names() const;

 private:
  std::vector<StageEntry> entries_;
};

// The COMAND graph: ingest → windows → pae → latents → clusters, l2m, t2l →
// generate → ik → evaluator → evaluate → report.
Registry DefaultRegistry();

}  // namespace comand
