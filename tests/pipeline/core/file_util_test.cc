#include "pipeline/core/file_util.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/parallel.h"
#include "pipeline/core/sha256.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(Sha256Hex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  std::string million(1000000, 'a');
  EXPECT_EQ(Sha256Hex(million),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(FileUtil, ReadsGzipTransparently) {
  // The manifest records the SHA-256 of the decompressed BVH bytes.
  const std::string path = testing::SharedPath(
      "data/bandai/dataset-1/data/dataset-1_bow_active_001.bvh.gz");
  EXPECT_EQ(Sha256Hex(ReadFile(path)),
            "dfca1bec17dbb0d9b105fb48d2ac35cd43961689704a1015694ddc66e05dac49");
}

TEST(FileUtil, TruncatedGzipIsRejected) {
  const std::string dir = testing::TestDir();
  std::ifstream in(
      testing::SharedPath(
          "data/bandai/dataset-1/data/dataset-1_bow_active_001.bvh.gz"),
      std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)),
                  std::istreambuf_iterator<char>());
  std::ofstream(dir + "/cut.bvh.gz", std::ios::binary)
      << raw.substr(0, raw.size() / 2);
  try {
    ReadFile(dir + "/cut.bvh.gz");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/cut.bvh.gz: "),
              std::string::npos);
  }
}

TEST(FileUtil, AtomicWriteReplacesAndCleansUp) {
  const std::string dir = testing::TestDir();
  WriteFileAtomic(dir + "/f.txt", "one");
  WriteFileAtomic(dir + "/f.txt", "two");
  EXPECT_EQ(ReadFile(dir + "/f.txt"), "two");
  std::ofstream(dir + "/g.txt.tmp123") << "leftover";
  EXPECT_EQ(RemoveTempFiles(dir), 1);
  EXPECT_FALSE(std::filesystem::exists(dir + "/g.txt.tmp123"));
  EXPECT_THROW(WriteFileAtomic(dir + "/missing/f.txt", "x"), InputError);
}

TEST(ParallelFor, RethrowsTheLowestFailingIndex) {
  for (int threads : {1, 2}) {
    try {
      ParallelFor(100, threads, Schedule::kDynamic, [](int64_t i) {
        if (i == 37 || i == 80)
          throw InputError("item" + std::to_string(i), "", "bad");
      });
      FAIL();
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "item37: bad");
    }
  }
}

}  // namespace
}  // namespace comand
