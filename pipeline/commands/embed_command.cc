// `comand embed` (architecture.md §2).

#include <CLI/CLI.hpp>

#include "pipeline/commands/commands.h"

namespace comand {

void AddEmbedCommand(CLI::App* app) {
  AddPending(app,
             "embed",
             "Evaluator embeddings from given inputs",
             "issue #7, evaluation");
}

}  // namespace comand
