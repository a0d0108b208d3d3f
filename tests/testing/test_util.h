#pragma once
// Helpers shared by every test binary (target comand_testing).

#include <functional>
#include <string>
#include <vector>

namespace comand::testing {

// A fresh, empty directory for the running test:
// <tmp>/comand_test/<Suite>.<Name> (removed and recreated on each call).
std::string TestDir();

// Absolute path of a file in the shared data folder (../shared beside the
// checkout, or $COMAND_SHARED): SharedPath("data/bandai/manifest.tsv").
std::string SharedPath(const std::string& relative);

// Path of the source tree / build tree (compile-time constants).
std::string SourceDir();
std::string BinaryDir();

// The exit status and the output (stdout and stderr together) of
// `<build>/comand ARGS` run through the shell.
struct CommandResult {
  int status = -1;  // exit status; -1 when killed by a signal
  std::string output;
};
CommandResult RunComand(const std::string& args);

// Runs `argv` (argv[0] is the program path). With kill_after_ms >= 0 it is
// sent SIGKILL after that many milliseconds. Returns true when the process
// exited normally with status 0.
bool RunProcess(const std::vector<std::string>& argv, int kill_after_ms = -1);

// Runs `argv` and sends it SIGKILL as soon as `kill_when()` returns true
// (polled every 5 ms). Returns true when the process was killed that way,
// false when it ended by itself first.
bool RunProcessKilledWhen(const std::vector<std::string>& argv,
                          const std::function<bool()>& kill_when);

// How a process ended, with its stdout and stderr kept apart.
struct ProcessResult {
  bool exited = false;  // ended by exit(); false when killed by a signal
  int exit_code = -1;   // exit status when `exited`
  int signal = 0;       // the signal that ended it when !exited
  std::string out, err;
  // "exit 1" or "signal 6 (Aborted)", for messages.
  std::string Describe() const;
};

// Runs `argv` (argv[0] is the program path, no shell) with `cwd` as its
// working directory when not empty, and returns how it ended with both
// streams. The child's stdin is /dev/null.
ProcessResult RunCaptured(const std::vector<std::string>& argv,
                          const std::string& cwd = "");

// RunCaptured on `<build>/comand ARGS...`.
ProcessResult RunComandCaptured(const std::vector<std::string>& args,
                                const std::string& cwd = "");

}  // namespace comand::testing
