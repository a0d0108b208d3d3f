#pragma once
// The stage graph of architecture.md §1 as a plain table (style.md §5: no
// static self-registration). Each entry names its inputs and a factory that
// builds the stage from the config, validating its section. The COMAND graph
// comes from the generated stage table (stage_table.h); tests build
// registries of their own stages.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/engine/stage.h"
#include "pipeline/engine/stage_table.h"

namespace comand {

struct StageEntry {
  std::string name;                 // "ingest", "windows", ...
  std::vector<std::string> inputs;  // upstream stages whose outputs it reads
  bool torch = false;               // its body runs in the torch plugin
  // Builds the stage from its config section (throws InputError on a bad
  // section).
  std::function<std::unique_ptr<Stage>(const Config&)> factory;
};

class Registry {
 public:
  // Entries must be in a topological order (inputs before users), each with
  // a factory.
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

// The stage of `row` bound to `config`: parameters resolved (and the
// section checked) now, code version StageCodeVersion(name); a torch
// stage runs through the plugin and its parameters include the resolved
// `threads` and `device` (libtorch results depend on both).
std::unique_ptr<Stage> MakeSpecStage(const StageTableRow& row,
                                     const Config& config);

// The registry of `table`'s stages, in its order. Aborts (a build error
// caught at start-up) when a row lacks its params or memory function, or a
// torch-free row its Run().
Registry RegistryFromTable(const std::vector<StageTableRow>& table);

// The COMAND graph: ingest → windows → pae → latents → clusters, l2m, t2l →
// generate → ik → evaluator → evaluate → report: RegistryFromTable of the
// generated StageTable().
Registry DefaultRegistry();

}  // namespace comand
