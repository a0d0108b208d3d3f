#pragma once
// Helpers of the PNG-writing tests (scatter plots, stick figures).

#include <cstdint>
#include <filesystem>
#include <string>

namespace comand::tsne::testing {

// An empty folder <tmp>/comand_test/<name>.
inline std::string TestDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "comand_test" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// The big-endian uint32 at `offset` of `bytes` (PNG IHDR: width at 16,
// height at 20).
inline uint32_t BigEndian32(const std::string& bytes, size_t offset) {
  uint32_t v = 0;
  for (size_t k = 0; k < 4; ++k)
    v = (v << 8) | static_cast<unsigned char>(bytes[offset + k]);
  return v;
}

}  // namespace comand::tsne::testing
