#pragma once
// Logging set-up and progress reporting (style.md §7).
//
// Everything logs through glog to stderr. Long loops report through
// Progress: on a terminal a single line redrawn in place
// ("ingest [312/524] 41.3 items/s, 5 s left"), otherwise a log line every
// `interval_seconds`; Finish() logs the one-line summary. The counted unit
// is "items" unless the caller names another ("steps" for training loops).

#include <chrono>
#include <cstdint>
#include <string>

namespace comand {

enum class Verbosity { kQuiet, kNormal, kVerbose };

// Initialises glog for a command-line program (stderr, no log files) once.
void InitLogging(const char* argv0, Verbosity verbosity);
Verbosity GetVerbosity();
void SetVerbosity(Verbosity verbosity);

class Progress {
 public:
  // `what` names the loop in the output ("ingest", "pae epoch 3"); `unit`
  // names what `total` counts ("items", "steps"), as the output prints it.
  Progress(std::string what,
           int64_t total,
           double interval_seconds = 10.0,
           std::string unit = "items");
  ~Progress();
  // Reports that `done` units of `total` are complete. Thread-compatible,
  // not thread-safe: call it from one thread (outside parallel regions, or
  // from the thread that owns the counter).
  void Update(int64_t done);
  // Adds `n` to the done count.
  void Advance(int64_t n = 1) { Update(done_ + n); }
  // Logs "<what>: <done> <unit> in <s> s (<rate>/s)<extra>" once.
  void Finish(const std::string& extra = "");
  double ElapsedSeconds() const;
  // "<what> [done/total] <rate> <unit>/s, <eta> left".
  std::string Line() const;

 private:
  std::string what_;
  std::string unit_;
  int64_t total_ = 0, done_ = 0;
  double interval_;
  bool tty_ = false, finished_ = false, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_report_;
};

// "12.3 s", "4 min 05 s", "1 h 02 min".
std::string FormatDuration(double seconds);

}  // namespace comand
