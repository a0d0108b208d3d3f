// The `comand` executable: one binary with subcommands (style.md §2).

#include <cstdlib>
#include <exception>

#include <glog/logging.h>

#include "pipeline/cli/commands.h"
#include "pipeline/core/error.h"
#include "pipeline/core/logging.h"

int main(int argc, char** argv) {
  comand::InitLogging(argv[0], comand::Verbosity::kNormal);
  try {
    return comand::RunCommand(argc, argv);
  } catch (const comand::InputError& e) {
    LOG(ERROR) << e.what();
  } catch (const comand::NotAvailableError& e) {
    LOG(ERROR) << e.what();
  } catch (const std::exception& e) {
    // libtorch's c10::Error derives from std::exception; the plugin's
    // stages turn it into InputError where the input is at fault.
    LOG(ERROR) << "internal error: " << e.what();
  }
  return EXIT_FAILURE;
}
