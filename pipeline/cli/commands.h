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

void AddGraphCommands(CLI::App* app);      // run, status
void AddMotionCommands(CLI::App* app);     // features, recover, bvh
void AddSynthesisCommands(CLI::App* app);  // generate, compose
void AddIkCommand(CLI::App* app);          // ik (ik_command.cc)
void AddMetricsCommand(CLI::App* app);     // metrics (metrics_command.cc)
void AddEmbedCommand(CLI::App* app);       // embed (embed_command.cc)
void AddConfigCommand(CLI::App* app);      // config (config_command.cc)

void AddTorchInfoCommand(CLI::App* app);  // torch-info

}  // namespace comand
