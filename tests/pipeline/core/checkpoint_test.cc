#include "pipeline/core/checkpoint.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "pipeline/core/file_util.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {
namespace fs = std::filesystem;

void Save(CheckpointStore* store, int64_t step) {
  std::ofstream(store->TempPathFor(step)) << "state " << step;
  store->Commit(step);
}

TEST(CheckpointStore, ResumesLatestUnderTheSameKey) {
  const std::string dir = testing::TestDir() + "/ckpt";
  {
    CheckpointStore store(dir, "key1");
    EXPECT_FALSE(store.LatestStep());
    for (int s = 0; s < 5; ++s) Save(&store, s);
  }
  CheckpointStore again(dir, "key1");
  ASSERT_TRUE(again.LatestStep());
  EXPECT_EQ(*again.LatestStep(), 4);
  EXPECT_EQ(ReadFile(again.PathFor(4).string()), "state 4");
  // keep_last = 2: older checkpoints are pruned.
  EXPECT_FALSE(fs::exists(again.PathFor(1)));
  EXPECT_TRUE(fs::exists(again.PathFor(3)));
}

TEST(CheckpointStore, OtherKeyStartsOver) {
  const std::string dir = testing::TestDir() + "/ckpt";
  {
    CheckpointStore store(dir, "key1");
    Save(&store, 0);
  }
  CheckpointStore other(dir, "key2");
  EXPECT_FALSE(other.LatestStep());
  EXPECT_FALSE(fs::exists(other.PathFor(0)));
}

TEST(CheckpointStore, UncommittedTempIsIgnoredAndRemoved) {
  const std::string dir = testing::TestDir() + "/ckpt";
  {
    CheckpointStore store(dir, "k");
    Save(&store, 0);
    std::ofstream(store.TempPathFor(1))
        << "half written";  // killed before Commit
  }
  CheckpointStore again(dir, "k");
  EXPECT_EQ(*again.LatestStep(), 0);
  EXPECT_FALSE(fs::exists(again.TempPathFor(1)));
}

}  // namespace
}  // namespace comand
