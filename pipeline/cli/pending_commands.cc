// Subcommands whose stages are not built yet: each says so and exits
// non-zero (no fake output). They are replaced as their issues land.

#include <CLI/CLI.hpp>

#include "pipeline/cli/commands.h"
#include "pipeline/core/error.h"

namespace comand {

void AddPending(CLI::App* app,
                const char* name,
                const char* what,
                const char* planned) {
  CLI::App* sub = app->add_subcommand(
      name, std::string(what) + " [not built yet: " + planned + "]");
  sub->allow_extras();
  const std::string message = std::string("comand ") + name +
                              ": not built in this version (" + planned + ")";
  sub->callback([message] { throw NotAvailableError(message); });
}

void AddPendingCommands(CLI::App*) {
  // None pending: generate and compose are synthesis_commands.cc.
}

}  // namespace comand
