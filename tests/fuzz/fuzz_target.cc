#include "tests/fuzz/fuzz_target.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <glog/logging.h>
#include <unistd.h>

namespace comand::fuzz {
namespace fs = std::filesystem;

namespace {

// The scratch folder, removed when the process exits normally (a crashing
// fuzzer leaves it behind under $TMPDIR, which is where it belongs).
struct ScratchDir {
  fs::path path;
  ScratchDir() {
    const char* tmp = std::getenv("TMPDIR");
    path = fs::path(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") /
           ("comand_fuzz_" + std::to_string(static_cast<long>(getpid())));
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

}  // namespace

const char* OutcomeName(Outcome outcome) {
  return outcome == Outcome::kParsed ? "parsed" : "rejected";
}

std::string WriteScratchFile(const std::string& name,
                             const std::string& bytes) {
  static const ScratchDir dir;
  const std::string path = (dir.path / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  CHECK(out.good()) << "cannot write the fuzz scratch file " << path;
  return path;
}

void InitFuzzer() { FLAGS_minloglevel = google::GLOG_ERROR; }

}  // namespace comand::fuzz
