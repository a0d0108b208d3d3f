#include <CLI/CLI.hpp>
#include <glog/logging.h>

#include "pipeline/cli/commands.h"
#include "pipeline/core/logging.h"

namespace comand {

int RunCommand(int argc, char** argv) {
  CLI::App app{
      "comand: Controllable Action-aware Manifold for 3D motion synthesis.\n"
      "An offline pipeline: ingest -> windows -> PAE -> latents -> clusters, "
      "L2M, T2L ->\n"
      "generate -> IK -> evaluator -> evaluate -> report. See README.md."};
  app.name("comand");
  app.require_subcommand(1);
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "Only warnings and errors");
  app.add_flag("-v,--verbose", verbose, "Detailed logs");
  app.parse_complete_callback([&] {
    SetVerbosity(quiet     ? Verbosity::kQuiet
                 : verbose ? Verbosity::kVerbose
                           : Verbosity::kNormal);
  });
  AddGraphCommands(&app);
  AddMotionCommands(&app);
  AddSynthesisCommands(&app);
  AddIkCommand(&app);
  AddMetricsCommand(&app);
  AddEmbedCommand(&app);
  AddConfigCommand(&app);
  AddTorchInfoCommand(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return 0;
}

}  // namespace comand
