// `comand metrics` (architecture.md §2).

#include <CLI/CLI.hpp>

#include "pipeline/commands/commands.h"

namespace comand {

void AddMetricsCommand(CLI::App* app) {
  AddPending(app,
             "metrics",
             "Metric math on given embeddings (JSON on stdout)",
             "issue #7, evaluation");
}

}  // namespace comand
