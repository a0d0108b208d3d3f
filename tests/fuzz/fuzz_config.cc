// Fuzzes the config path of `comand run` and `comand status` up to, not
// including, running a stage (pipeline/core/config.h,
// pipeline/engine/runner.h): YAML parsing, --set overrides, the globals, every
// stage's option reader and Check(), and the unknown-section check. The input
// is YAML text; after a NUL byte, each further NUL-separated piece is one
// `--set key=value`.

#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/engine/registry.h"
#include "pipeline/engine/runner.h"
#include "tests/fuzz/fuzz_targets.h"

namespace comand::fuzz {

Outcome FuzzConfig(const std::string& input) {
  const size_t nul = input.find('\0');
  const std::string yaml = input.substr(0, nul);
  std::vector<std::string> sets;
  for (size_t begin = nul; begin != std::string::npos;) {
    const size_t end = input.find('\0', begin + 1);
    sets.push_back(input.substr(
        begin + 1, end == std::string::npos ? end : end - begin - 1));
    begin = end;
  }
  return Guard([&] {
    const Config config = Config::FromString("fuzz.yaml", yaml, sets);
    const Registry registry = DefaultRegistry();
    // Building the runner validates every section; nothing runs.
    const Runner runner(registry, config, {"fuzz-run", "", {}});
    config.Dump();
  });
}

}  // namespace comand::fuzz

COMAND_FUZZ_ENTRY(comand::fuzz::FuzzConfig)
