#include "tests/testing/test_util.h"

#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

namespace comand::testing {
namespace fs = std::filesystem;

std::string TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "unknown";
  if (info != nullptr)
    name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  const fs::path dir = fs::temp_directory_path() / "comand_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string SharedPath(const std::string& relative) {
  const char* env = std::getenv("COMAND_SHARED");
  const fs::path base = env != nullptr
                            ? fs::path(env)
                            : fs::path(COMAND_SOURCE_DIR) / ".." / "shared";
  return fs::weakly_canonical(base / relative).string();
}

std::string SourceDir() { return COMAND_SOURCE_DIR; }
std::string BinaryDir() { return COMAND_BINARY_DIR; }

}  // namespace comand::testing
