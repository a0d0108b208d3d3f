#include "pipeline/engine/memory_estimate.h"

#include <fstream>
#include <string>

namespace comand {
namespace {

// A "Key:   1234 kB" line of /proc/self/status, in bytes; -1 when absent.
int64_t ProcStatusBytes(const std::string& key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.compare(0, key.size() + 1, key + ":") != 0) continue;
    try {
      return std::stoll(line.substr(key.size() + 1)) * 1024;
    } catch (const std::exception&) {
      return -1;
    }
  }
  return -1;
}

}  // namespace

bool ResetPeakRss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5" << std::flush;
  return static_cast<bool>(out);
}

int64_t PeakRssBytes() { return ProcStatusBytes("VmHWM"); }
int64_t CurrentRssBytes() { return ProcStatusBytes("VmRSS"); }

}  // namespace comand
