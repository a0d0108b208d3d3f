#pragma once
// The `comand` subcommands (architecture.md §2). Each Add*Commands() adds its
// subcommands to the CLI11 app; the callbacks throw InputError or
// NotAvailableError on failure, which main() reports (style.md §6).

namespace CLI {
class App;
}

namespace comand {

// Parses argv and runs the chosen subcommand. Returns the exit status.
int RunCommand(int argc, char** argv);

void AddGraphCommands(CLI::App* app);   // run, status
void AddMotionCommands(CLI::App* app);  // features, recover, bvh
void AddPendingCommands(
    CLI::App* app);  // ik, metrics, generate, compose, embed
void AddTorchInfoCommand(CLI::App* app);  // torch-info

}  // namespace comand
