#include "pipeline/core/json_io.h"

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"

namespace comand {

Json ReadJson(const std::string& path) {
  const std::string text = ReadFile(path);
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(path, "", std::string("invalid JSON: ") + e.what());
  }
}

void WriteJson(const std::string& path, const Json& value) {
  WriteFileAtomic(path, value.dump(2) + "\n");
}

std::string CanonicalJson(const Json& value) { return value.dump(); }

}  // namespace comand
