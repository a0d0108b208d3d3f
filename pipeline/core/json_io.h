#pragma once
// JSON reports: read, and write atomically with stable formatting (2-space
// indent, keys in sorted order as nlohmann::json stores them), so equal
// content gives equal bytes and equal hashes.

#include <string>

#include <nlohmann/json.hpp>

namespace comand {

using Json = nlohmann::json;

// Throws InputError naming `path` on a missing file or a syntax error.
Json ReadJson(const std::string& path);
// Writes `value` (indent 2, trailing newline) through a temporary file.
void WriteJson(const std::string& path, const Json& value);
// Compact canonical text (sorted keys, no spaces): what parameter hashes cover.
std::string CanonicalJson(const Json& value);

}  // namespace comand
