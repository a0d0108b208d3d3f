#pragma once
// YAML configs with strict validation (style.md §4, architecture.md §3).
//
// A config has top-level `device`, `threads`, `seed` and `memory_limit_mb`
// and one section per stage. Every error names the file, the line and the
// dotted key:
//   configs/smoke.yaml:3: clusters.k: cannot parse 'ten' as an integer
// Values given with `--set key=value` go through the same parsing and checks;
// their errors name the flag instead of a line:
//   --set clusters.k=0: clusters.k: must be > 1, got 0

#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace comand {

// Where each --set key came from ("--set a.b=3"), shared by all nodes.
using OverrideSources = std::map<std::string, std::string>;

// A YAML mapping node with its file, its dotted path and the override map.
class ConfigNode {
 public:
  ConfigNode(const YAML::Node& node,
             std::string file,
             std::string path,
             std::shared_ptr<const OverrideSources> overrides);

  // "file:LINE" of this node (or the --set flag that created it).
  std::string source() const;
  // "file:LINE" of `key` inside this node, or the --set flag.
  std::string SourceOf(const std::string& key) const;
  // Dotted key of `key` inside this node: "clusters.k".
  std::string KeyPath(const std::string& key) const;
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }

  bool Has(const std::string& key) const;
  // Reads `key` into *out when present; leaves *out (the default) otherwise.
  // Throws InputError naming the source and key when the value cannot be
  // parsed as the field's type. Supported: bool, int, int64_t, uint64_t,
  // double, std::string, and std::vector of int/double/std::string.
  template <typename T>
  void Read(const std::string& key, T* out) const;
  // The child mapping `key` (an empty mapping when absent). Throws when the
  // key holds a scalar or a list.
  ConfigNode Child(const std::string& key) const;
  // Keys present in this mapping, in file order.
  std::vector<std::string> Keys() const;
  // Throws InputError naming the first key not in `allowed` (catches typos).
  void RejectUnknownKeys(std::initializer_list<const char*> allowed) const;
  void RejectUnknownKeys(const std::vector<std::string>& allowed) const;

  const YAML::Node& yaml() const { return node_; }

  // An empty node for options built in code; `source` names them in errors.
  static ConfigNode Detached(const std::string& source,
                             const std::string& path = "");

 private:
  YAML::Node node_;
  std::string file_, path_;
  std::shared_ptr<const OverrideSources> overrides_;
};

// Top-level settings outside the stage sections (architecture.md §3).
struct GlobalOptions {
  std::string device = "cpu";  // cpu | cuda | cuda:N
  int threads = 0;             // 0: all cores (libtorch, OpenMP and BLAS)
  uint64_t seed = 0;           // base of every seed in the run
  // Resident memory the run may use, in MiB (2^20 bytes); 0: no limit. The
  // runner refuses a stage whose estimate exceeds it and fails one whose
  // peak RSS did (pipeline/engine/memory_estimate.h).
  int64_t memory_limit_mb = 0;
};

// The documentation rows of the top-level keys (pipeline/core/options.h;
// section ""), from the same field list the config reads them with.
struct OptionDoc;
std::vector<OptionDoc> GlobalOptionDocs();

// A loaded config file with --set overrides applied.
class Config {
 public:
  // Loads `path` and applies each "key=value" of `sets` in order. Throws
  // InputError on YAML syntax errors (with the line), on a malformed --set,
  // and on bad top-level values. Section contents are validated by the
  // stages' option readers.
  static Config Load(const std::string& path,
                     const std::vector<std::string>& sets = {});
  // Parses YAML text (tests); `source` is used as the file name.
  static Config FromString(const std::string& source,
                           const std::string& yaml,
                           const std::vector<std::string>& sets = {});

  const std::string& path() const { return path_; }
  // The file's stem: "configs/smoke.yaml" -> "smoke".
  std::string name() const;
  const GlobalOptions& global() const { return global_; }
  // The section of a stage (empty when absent).
  ConfigNode Section(const std::string& name) const;
  ConfigNode Root() const;
  // Throws naming the first top-level key that is neither a global key nor
  // one of `sections`.
  void RejectUnknownSections(const std::vector<std::string>& sections) const;
  // The merged config as YAML text (written into run outputs), without the
  // top-level `threads`, `device` and `memory_limit_mb`: they do not change
  // what the stages without libtorch compute, whose outputs must not depend
  // on them.
  std::string Dump() const;

 private:
  void ApplySet(const std::string& assignment);
  void ReadGlobals();

  std::string path_;
  YAML::Node root_;
  std::shared_ptr<OverrideSources> overrides_;
  GlobalOptions global_;
};

// Option checks for the field `key` of `node`'s section: they throw
// InputError("<file>:<line of key>", "<section>.<key>", "must be > 1, got 0").
// Option structs take the node they were read from in Check(); options built
// in code pass ConfigNode::Detached("<what>").
void CheckGt(const ConfigNode& node,
             const std::string& key,
             double value,
             double bound);
void CheckGe(const ConfigNode& node,
             const std::string& key,
             double value,
             double bound);
void CheckLe(const ConfigNode& node,
             const std::string& key,
             double value,
             double bound);
void CheckOneOf(const ConfigNode& node,
                const std::string& key,
                const std::string& value,
                const std::vector<std::string>& allowed);

// The same with an explicit source and full key.
void CheckGt(const std::string& source,
             const std::string& key,
             double value,
             double bound);
void CheckGe(const std::string& source,
             const std::string& key,
             double value,
             double bound);
void CheckLe(const std::string& source,
             const std::string& key,
             double value,
             double bound);
void CheckOneOf(const std::string& source,
                const std::string& key,
                const std::string& value,
                const std::vector<std::string>& allowed);

}  // namespace comand
