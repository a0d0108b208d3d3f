#include "pipeline/core/config.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/core/options.h"

namespace comand {
namespace {

std::string Join(const std::string& a, const std::string& b) {
  return a.empty() ? b : a + "." + b;
}

std::string ScalarText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

template <typename T>
const char* TypeName();
template <>
const char* TypeName<bool>() {
  return "a boolean (true/false)";
}
template <>
const char* TypeName<int>() {
  return "an integer";
}
template <>
const char* TypeName<int64_t>() {
  return "an integer";
}
template <>
const char* TypeName<uint64_t>() {
  return "a non-negative integer";
}
template <>
const char* TypeName<double>() {
  return "a number";
}
template <>
const char* TypeName<std::string>() {
  return "a string";
}

// yaml-cpp converts "1.5" to int by truncation in some versions and accepts
// "yes" as a bool; be strict instead.
template <typename T>
bool ParseScalar(const YAML::Node& node, T* out) {
  if (!node.IsScalar()) return false;
  const std::string& s = node.Scalar();
  if constexpr (std::is_same_v<T, bool>) {
    if (s == "true" || s == "True") return *out = true, true;
    if (s == "false" || s == "False") return *out = false, true;
    return false;
  } else if constexpr (std::is_same_v<T, std::string>) {
    *out = s;
    return true;
  } else if constexpr (std::is_integral_v<T>) {
    if (s.empty()) return false;
    size_t used = 0;
    try {
      if constexpr (std::is_unsigned_v<T>) {
        if (s[0] == '-') return false;
        const unsigned long long v = std::stoull(s, &used);
        if (used != s.size()) return false;
        *out = static_cast<T>(v);
      } else {
        const long long v = std::stoll(s, &used);
        if (used != s.size()) return false;
        if (v < std::numeric_limits<T>::min() ||
            v > std::numeric_limits<T>::max())
          return false;
        *out = static_cast<T>(v);
      }
    } catch (const std::exception&) {
      return false;
    }
    return true;
  } else {
    if (s.empty()) return false;
    size_t used = 0;
    try {
      *out = std::stod(s, &used);
    } catch (const std::exception&) {
      return false;
    }
    return used == s.size();
  }
}

}  // namespace

ConfigNode::ConfigNode(const YAML::Node& node,
                       std::string file,
                       std::string path,
                       std::shared_ptr<const OverrideSources> overrides)
    : node_(node),
      file_(std::move(file)),
      path_(std::move(path)),
      overrides_(std::move(overrides)) {}

ConfigNode ConfigNode::Detached(const std::string& source,
                                const std::string& path) {
  return ConfigNode(YAML::Node(YAML::NodeType::Map),
                    source,
                    path,
                    std::make_shared<OverrideSources>());
}

std::string ConfigNode::source() const {
  if (overrides_) {
    const auto it = overrides_->find(path_);
    if (it != overrides_->end()) return it->second;
  }
  if (node_.IsDefined() && !node_.IsNull() && node_.Mark().line >= 0 &&
      node_.Mark().pos >= 0 &&
      !(node_.IsMap() && node_.size() == 0 && node_.Mark().line == 0 &&
        node_.Mark().pos == 0)) {
    return file_ + ":" + std::to_string(node_.Mark().line + 1);
  }
  return file_;
}

std::string ConfigNode::SourceOf(const std::string& key) const {
  if (overrides_) {
    const auto it = overrides_->find(KeyPath(key));
    if (it != overrides_->end()) return it->second;
  }
  if (node_.IsMap()) {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (it->first.Scalar() == key)
        return file_ + ":" + std::to_string(it->first.Mark().line + 1);
    }
  }
  return source();
}

std::string ConfigNode::KeyPath(const std::string& key) const {
  return Join(path_, key);
}

bool ConfigNode::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined();
}

template <typename T>
void ConfigNode::Read(const std::string& key, T* out) const {
  if (!Has(key)) return;
  const YAML::Node value = node_[key];
  if constexpr (std::is_same_v<T, std::vector<int>> ||
                std::is_same_v<T, std::vector<double>> ||
                std::is_same_v<T, std::vector<std::string>>) {
    using E = typename T::value_type;
    if (!value.IsSequence()) {
      throw InputError(SourceOf(key),
                       KeyPath(key),
                       std::string("expected a list of ") + TypeName<E>() +
                           "s, got '" + ScalarText(value) + "'");
    }
    T result;
    for (size_t i = 0; i < value.size(); ++i) {
      E e{};
      if (!ParseScalar(value[i], &e)) {
        throw InputError(
            SourceOf(key),
            KeyPath(key) + "[" + std::to_string(i) + "]",
            "cannot parse '" + ScalarText(value[i]) + "' as " + TypeName<E>());
      }
      result.push_back(e);
    }
    *out = std::move(result);
  } else {
    T v{};
    if (!ParseScalar(value, &v)) {
      throw InputError(
          SourceOf(key),
          KeyPath(key),
          "cannot parse '" + ScalarText(value) + "' as " + TypeName<T>());
    }
    *out = v;
  }
}

template void ConfigNode::Read<bool>(const std::string&, bool*) const;
template void ConfigNode::Read<int>(const std::string&, int*) const;
template void ConfigNode::Read<int64_t>(const std::string&, int64_t*) const;
template void ConfigNode::Read<uint64_t>(const std::string&, uint64_t*) const;
template void ConfigNode::Read<double>(const std::string&, double*) const;
template void ConfigNode::Read<std::string>(const std::string&,
                                            std::string*) const;
template void ConfigNode::Read<std::vector<int>>(const std::string&,
                                                 std::vector<int>*) const;
template void ConfigNode::Read<std::vector<double>>(const std::string&,
                                                    std::vector<double>*) const;
template void ConfigNode::Read<std::vector<std::string>>(
    const std::string&, std::vector<std::string>*) const;

ConfigNode ConfigNode::Child(const std::string& key) const {
  if (!Has(key) || node_[key].IsNull()) {
    return ConfigNode(
        YAML::Node(YAML::NodeType::Map), file_, KeyPath(key), overrides_);
  }
  const YAML::Node child = node_[key];
  if (!child.IsMap()) {
    throw InputError(
        SourceOf(key),
        KeyPath(key),
        "expected a section (mapping), got '" + ScalarText(child) + "'");
  }
  return ConfigNode(child, file_, KeyPath(key), overrides_);
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (auto it = node_.begin(); it != node_.end(); ++it)
    keys.push_back(it->first.Scalar());
  return keys;
}

void ConfigNode::RejectUnknownKeys(
    std::initializer_list<const char*> allowed) const {
  RejectUnknownKeys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void ConfigNode::RejectUnknownKeys(
    const std::vector<std::string>& allowed) const {
  for (const std::string& key : Keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(
          SourceOf(key), KeyPath(key), "unknown key (allowed: " + list + ")");
    }
  }
}

// ------------------------------------------------------------------ Config

Config Config::Load(const std::string& path,
                    const std::vector<std::string>& sets) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "", "config file not found");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return FromString(path, ss.str(), sets);
}

Config Config::FromString(const std::string& source,
                          const std::string& yaml,
                          const std::vector<std::string>& sets) {
  Config c;
  c.path_ = source;
  c.overrides_ = std::make_shared<OverrideSources>();
  try {
    c.root_ = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1),
                     "",
                     "YAML syntax error: " + e.msg);
  }
  if (c.root_.IsNull()) c.root_ = YAML::Node(YAML::NodeType::Map);
  if (!c.root_.IsMap())
    throw InputError(source, "", "a config must be a mapping of sections");
  for (const std::string& s : sets) c.ApplySet(s);
  c.ReadGlobals();
  return c;
}

void Config::ApplySet(const std::string& assignment) {
  const std::string flag = "--set " + assignment;
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(flag, "", "expected key=value");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(flag, key, "cannot parse value '" + text + "': " + e.msg);
  }
  // Walk/create the mapping path; yaml-cpp nodes are references.
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw InputError(flag, key, "empty component in the key");
    parts.push_back(part);
  }
  YAML::Node node = root_;
  std::string dotted;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    dotted = Join(dotted, parts[i]);
    if (!node[parts[i]].IsDefined() || node[parts[i]].IsNull()) {
      node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      (*overrides_)[dotted] = flag;
    }
    if (!node[parts[i]].IsMap())
      throw InputError(flag, dotted, "is not a section");
    node.reset(node[parts[i]]);
  }
  node[parts.back()] = value;
  (*overrides_)[key] = flag;
}

namespace {

const OptionList<GlobalOptions>& GlobalOptionFields() {
  using O = GlobalOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION(O, device, "libtorch device of the torch stages")
                   .Documented("cpu | cuda | cuda:N"))
          .Add(COMAND_OPTION(
                   O, threads, "0: all cores (libtorch, OpenMP and BLAS)")
                   .Ge(0))
          .Add(COMAND_OPTION(O, seed, "base of every seed in the run"))
          .Add(COMAND_OPTION(O,
                             memory_limit_mb,
                             "MiB of resident memory the run may use; 0: no "
                             "limit")
                   .Ge(0))
          .Checked([](const O& o, const ConfigNode& root) {
            GlobalOptionFields().CheckRanges(o, root);
            if (o.device != "cpu" && o.device.rfind("cuda", 0) != 0) {
              throw InputError(
                  root.SourceOf("device"),
                  "device",
                  "expected cpu, cuda or cuda:N, got '" + o.device + "'");
            }
          });
  return list;
}

}  // namespace

std::vector<OptionDoc> GlobalOptionDocs() {
  return GlobalOptionFields().Docs("");
}

void Config::ReadGlobals() {
  // The root holds the stage sections too: RejectUnknownSections checks it.
  GlobalOptionFields().Read(Root(), &global_, /*reject_unknown=*/false);
}

std::string Config::name() const {
  return std::filesystem::path(path_).stem().string();
}

ConfigNode Config::Root() const {
  return ConfigNode(root_, path_, "", overrides_);
}

ConfigNode Config::Section(const std::string& name) const {
  return Root().Child(name);
}

void Config::RejectUnknownSections(
    const std::vector<std::string>& sections) const {
  std::vector<std::string> allowed = GlobalOptionFields().Keys();
  allowed.insert(allowed.end(), sections.begin(), sections.end());
  Root().RejectUnknownKeys(allowed);
}

std::string Config::Dump() const {
  YAML::Node copy = YAML::Clone(root_);
  copy.remove("threads");
  copy.remove("device");
  copy.remove("memory_limit_mb");
  YAML::Emitter e;
  e << copy;
  return std::string(e.c_str()) + "\n";
}

// ------------------------------------------------------------------ checks

namespace {
std::string Num(double v) {
  std::ostringstream ss;
  ss << v;
  return ss.str();
}
}  // namespace

void CheckGt(const std::string& source,
             const std::string& key,
             double value,
             double bound) {
  if (!(value > bound))
    throw InputError(
        source, key, "must be > " + Num(bound) + ", got " + Num(value));
}
void CheckGe(const std::string& source,
             const std::string& key,
             double value,
             double bound) {
  if (!(value >= bound))
    throw InputError(
        source, key, "must be >= " + Num(bound) + ", got " + Num(value));
}
void CheckLe(const std::string& source,
             const std::string& key,
             double value,
             double bound) {
  if (!(value <= bound))
    throw InputError(
        source, key, "must be <= " + Num(bound) + ", got " + Num(value));
}
void CheckOneOf(const std::string& source,
                const std::string& key,
                const std::string& value,
                const std::vector<std::string>& allowed) {
  if (std::find(allowed.begin(), allowed.end(), value) != allowed.end()) return;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + a;
  throw InputError(
      source, key, "must be one of " + list + ", got '" + value + "'");
}

void CheckGt(const ConfigNode& n,
             const std::string& key,
             double value,
             double bound) {
  CheckGt(n.SourceOf(key), n.KeyPath(key), value, bound);
}
void CheckGe(const ConfigNode& n,
             const std::string& key,
             double value,
             double bound) {
  CheckGe(n.SourceOf(key), n.KeyPath(key), value, bound);
}
void CheckLe(const ConfigNode& n,
             const std::string& key,
             double value,
             double bound) {
  CheckLe(n.SourceOf(key), n.KeyPath(key), value, bound);
}
void CheckOneOf(const ConfigNode& n,
                const std::string& key,
                const std::string& value,
                const std::vector<std::string>& allowed) {
  CheckOneOf(n.SourceOf(key), n.KeyPath(key), value, allowed);
}

}  // namespace comand
