// `comand run` and `comand status`.

#include <iostream>

#include <CLI/CLI.hpp>
#include <glog/logging.h>

#include "pipeline/cli/commands.h"
#include "pipeline/core/config.h"
#include "pipeline/engine/runner.h"

namespace comand {
namespace {

struct GraphArgs {
  std::string config;
  std::string work_dir;
  std::string until;
  std::vector<std::string> force;
  std::vector<std::string> sets;
};

void DoRun(const GraphArgs& a) {
  const Config config = Config::Load(a.config, a.sets);
  const Registry registry = DefaultRegistry();
  Runner runner(registry, config, {a.work_dir, a.until, a.force});
  const RunSummary s = runner.Run();
  LOG(INFO) << "run " << config.name() << ": " << s.ran.size()
            << " stages ran, " << s.reused.size() << " reused; outputs in "
            << runner.work_dir().string();
}

void DoStatus(const GraphArgs& a) {
  const Config config = Config::Load(a.config, a.sets);
  const Registry registry = DefaultRegistry();
  Runner runner(registry, config, {a.work_dir, "", {}});
  for (const StageStatus& s : runner.Status())
    std::cout << FormatStatus(s) << "\n";
}

}  // namespace

void AddGraphCommands(CLI::App* app) {
  auto args = std::make_shared<GraphArgs>();
  CLI::App* run = app->add_subcommand(
      "run", "Run the stage graph; unchanged stages are reused");
  run->add_option("config", args->config, "Config file (configs/default.yaml)")
      ->required();
  run->add_option("--workdir",
                  args->work_dir,
                  "Work directory (default runs/<config name>)");
  run->add_option(
      "--until", args->until, "Last stage to run (with everything it needs)");
  run->add_option("--force",
                  args->force,
                  "Rerun STAGE even if up to date ('all' for every stage)");
  run->add_option("--set",
                  args->sets,
                  "Override a config key: --set pae.epochs=3 (repeatable)");
  run->callback([args] { DoRun(*args); });

  CLI::App* status = app->add_subcommand(
      "status", "Show each stage: done / stale (why) / missing");
  status->add_option("config", args->config, "Config file")->required();
  status->add_option("--workdir",
                     args->work_dir,
                     "Work directory (default runs/<config name>)");
  status->add_option("--set", args->sets, "Override a config key (as for run)");
  status->callback([args] { DoStatus(*args); });
}

}  // namespace comand
