#include "pipeline/core/options.h"

#include <sstream>

#include "pipeline/core/error.h"

namespace comand::options_internal {

template <>
const char* TypeName<bool>() {
  return "bool";
}
template <>
const char* TypeName<int>() {
  return "int";
}
template <>
const char* TypeName<int64_t>() {
  return "int64";
}
template <>
const char* TypeName<uint64_t>() {
  return "uint64";
}
template <>
const char* TypeName<double>() {
  return "double";
}
template <>
const char* TypeName<std::string>() {
  return "string";
}
template <>
const char* TypeName<std::vector<double>>() {
  return "list of double";
}
template <>
const char* TypeName<std::vector<int>>() {
  return "list of int";
}
template <>
const char* TypeName<std::vector<std::string>>() {
  return "list of string";
}

std::string DefaultText(const Json& value) { return value.dump(); }

std::string Number(double value) {
  std::ostringstream ss;
  ss << value;
  return ss.str();
}

void CheckOdd(const ConfigNode& node,
              const std::string& key,
              int64_t value,
              const std::string& note) {
  if (value % 2 != 0) return;
  throw InputError(node.SourceOf(key),
                   node.KeyPath(key),
                   "must be odd" + note + ", got " + std::to_string(value));
}

void CheckLt(const ConfigNode& node,
             const std::string& key,
             double value,
             double bound) {
  if (value < bound) return;
  throw InputError(node.SourceOf(key),
                   node.KeyPath(key),
                   "must be < " + Number(bound) + ", got " + Number(value));
}

std::string Rule::Text() const {
  switch (kind) {
    case kGt:
      return "> " + Number(bound);
    case kGe:
      return ">= " + Number(bound);
    case kLt:
      return "< " + Number(bound);
    case kLe:
      return "<= " + Number(bound);
    case kOneOf: {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + a;
      return list;
    }
    case kOdd:
      return "odd";
  }
  return "";
}

}  // namespace comand::options_internal
