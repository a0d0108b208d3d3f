// A `comand run` over the fake stages (fake_stages.h), for the kill-and-
// resume test: fake_pipeline CONFIG WORKDIR [--set key=value]...

#include <cstdlib>
#include <string>
#include <vector>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/logging.h"
#include "pipeline/engine/runner.h"
#include "tests/pipeline/engine/fake_stages.h"

int main(int argc, char** argv) {
  comand::InitLogging(argv[0], comand::Verbosity::kQuiet);
  if (argc < 3) return 2;
  std::vector<std::string> sets;
  for (int i = 3; i + 1 < argc; i += 2) sets.push_back(argv[i + 1]);
  try {
    const comand::Config config = comand::Config::Load(argv[1], sets);
    const comand::Registry registry = comand::testing::FakeRegistry();
    comand::Runner runner(registry, config, {argv[2], "", {}});
    runner.Run();
  } catch (const std::exception& e) {
    LOG(ERROR) << e.what();
    return 1;
  }
  return 0;
}
