#include "pipeline/core/error.h"

namespace comand {
namespace {

std::string Compose(const std::string& source,
                    const std::string& field,
                    const std::string& problem) {
  std::string out = source;
  if (!field.empty()) out += (out.empty() ? "" : ": ") + field;
  out += (out.empty() ? "" : ": ") + problem;
  return out;
}

}  // namespace

InputError::InputError(const std::string& source,
                       const std::string& field,
                       const std::string& problem)
    : std::runtime_error(Compose(source, field, problem)),
      source_(source),
      field_(field),
      problem_(problem) {}

}  // namespace comand
