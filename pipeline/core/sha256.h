#pragma once
// Streaming SHA-256 (FIPS 180-4), for content hashes of artifacts.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace comand {

class Sha256 {
 public:
  Sha256();
  void Update(const void* data, size_t size);
  // Lower-case hexadecimal digest. The object must not be updated afterwards.
  std::string HexDigest();

 private:
  void Block(const uint8_t* block);
  std::array<uint32_t, 8> state_;
  std::array<uint8_t, 64> buffer_;
  size_t buffered_ = 0;
  uint64_t total_bytes_ = 0;
};

}  // namespace comand
