// `comand ik` (architecture.md §2).

#include <CLI/CLI.hpp>

#include "pipeline/commands/commands.h"

namespace comand {

void AddIkCommand(CLI::App* app) {
  AddPending(app,
             "ik",
             "Joint positions -> rotations -> full 263-d features",
             "issue #6, inverse kinematics");
}

}  // namespace comand
