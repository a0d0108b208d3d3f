#include "pipeline/core/logging.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <glog/logging.h>
#include <unistd.h>

namespace comand {
namespace {
Verbosity g_verbosity = Verbosity::kNormal;
}  // namespace

void InitLogging(const char* argv0, Verbosity verbosity) {
  static bool initialised = false;
  if (!initialised) {
    FLAGS_logtostderr = true;
    FLAGS_colorlogtostderr = isatty(STDERR_FILENO) != 0;
    google::InitGoogleLogging(argv0);
    initialised = true;
  }
  SetVerbosity(verbosity);
}

void SetVerbosity(Verbosity verbosity) {
  g_verbosity = verbosity;
  FLAGS_minloglevel =
      verbosity == Verbosity::kQuiet ? google::GLOG_WARNING : google::GLOG_INFO;
  FLAGS_v = verbosity == Verbosity::kVerbose ? 2 : 0;
}

Verbosity GetVerbosity() { return g_verbosity; }

std::string FormatDuration(double s) {
  char buf[64];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) {
    std::snprintf(buf, sizeof(buf), "%.1f s", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof(buf), "%d min %02d s", int(s) / 60, int(s) % 60);
  } else {
    std::snprintf(
        buf, sizeof(buf), "%d h %02d min", int(s) / 3600, (int(s) % 3600) / 60);
  }
  return buf;
}

Progress::Progress(std::string what,
                   int64_t total,
                   double interval_seconds,
                   std::string unit)
    : what_(std::move(what)),
      unit_(std::move(unit)),
      total_(total),
      interval_(interval_seconds),
      tty_(isatty(STDERR_FILENO) != 0 && g_verbosity != Verbosity::kQuiet),
      start_(std::chrono::steady_clock::now()),
      last_report_(start_) {}

Progress::~Progress() {
  if (drawn_ && !finished_) std::fputc('\n', stderr);
}

double Progress::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                       start_)
      .count();
}

std::string Progress::Line() const {
  const double elapsed = ElapsedSeconds();
  const double rate = elapsed > 0 ? done_ / elapsed : 0;
  std::ostringstream ss;
  ss << what_ << " [" << done_ << "/" << total_ << "] ";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", rate);
  ss << buf << " " << unit_ << "/s";
  if (rate > 0 && total_ > done_)
    ss << ", " << FormatDuration((total_ - done_) / rate) << " left";
  return ss.str();
}

void Progress::Update(int64_t done) {
  done_ = done;
  if (g_verbosity == Verbosity::kQuiet) return;
  const auto now = std::chrono::steady_clock::now();
  const double since =
      std::chrono::duration<double>(now - last_report_).count();
  if (tty_) {
    if (since < 0.2 && done_ < total_) return;
    std::fprintf(stderr, "\r\033[K%s", Line().c_str());
    std::fflush(stderr);
    drawn_ = true;
  } else {
    if (since < interval_) return;
    LOG(INFO) << Line();
  }
  last_report_ = now;
}

void Progress::Finish(const std::string& extra) {
  if (finished_) return;
  finished_ = true;
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  const double elapsed = ElapsedSeconds();
  char rate[32];
  std::snprintf(
      rate, sizeof(rate), "%.1f", elapsed > 0 ? done_ / elapsed : 0.0);
  LOG(INFO) << what_ << ": " << done_ << " " << unit_ << " in "
            << FormatDuration(elapsed) << " (" << rate << "/s)" << extra;
}

}  // namespace comand
