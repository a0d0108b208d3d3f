#include "eval/protocol.h"

#include <gtest/gtest.h>

#include "pipeline/core/error.h"

namespace comand::eval {
namespace {

TEST(ProtocolSettings, PoolSize) {
  EXPECT_EQ(PoolSize(4384), 32);
  EXPECT_EQ(PoolSize(320), 32);  // ten blocks of 32
  EXPECT_EQ(PoolSize(319), 31);  // floor(N / 10)
  EXPECT_EQ(PoolSize(50), 5);    // Bandai-sized
  EXPECT_EQ(PoolSize(20), 2);
  EXPECT_THROW(PoolSize(19), InputError);
}

TEST(ProtocolSettings, DiversityTimes) {
  EXPECT_EQ(DiversityTimes(4384), 300);
  EXPECT_EQ(DiversityTimes(600), 300);
  EXPECT_EQ(DiversityTimes(599), 299);
  EXPECT_EQ(DiversityTimes(51), 25);
  EXPECT_EQ(DiversityTimes(2), 1);
  EXPECT_THROW(DiversityTimes(1), InputError);
}

TEST(ProtocolSettings, Nominal) {
  // HumanML3D-sized: the official protocol.
  const ProtocolSettings p = ComputeProtocolSettings(4646, 1, 512);
  EXPECT_EQ(p.pool, 32);
  EXPECT_EQ(p.n_blocks, 145);
  EXPECT_EQ(p.n_evaluated, 4640);
  EXPECT_EQ(p.diversity_times, 300);
  EXPECT_EQ(p.mm_num_samples, 100);
  EXPECT_EQ(p.mm_num_repeats, 30);
  EXPECT_EQ(p.mm_num_times, 10);
  EXPECT_EQ(p.replications, 20);
  EXPECT_FALSE(p.fid_singular);
  EXPECT_TRUE(p.official);
  const nlohmann::json j = p.ToJson();
  EXPECT_EQ(j.at("pool"), 32);
  EXPECT_EQ(j.at("diversity_times"), 300);
  EXPECT_EQ(j.at("crops_per_item"), 1);
  EXPECT_EQ(j.at("n_items"), 4646);
  EXPECT_EQ(j.at("embedding_size"), 512);
}

TEST(ProtocolSettings, SmallDataSet) {
  // Bandai-like: 50 test clips, 4 crops each, a 128-d evaluator.
  const ProtocolSettings p = ComputeProtocolSettings(50, 4, 128);
  EXPECT_EQ(p.n_samples, 200);
  EXPECT_EQ(p.pool, 20);
  EXPECT_EQ(p.n_blocks, 10);
  EXPECT_EQ(p.n_evaluated, 200);
  EXPECT_EQ(p.diversity_times, 100);
  EXPECT_EQ(p.mm_num_samples, 50);
  EXPECT_FALSE(p.fid_singular);
  EXPECT_FALSE(p.official);
  // One crop: 50 samples, pool 5, FID on 50 <= 128 dims is singular.
  const ProtocolSettings q = ComputeProtocolSettings(50, 1, 128);
  EXPECT_EQ(q.pool, 5);
  EXPECT_EQ(q.n_evaluated, 50);
  EXPECT_EQ(q.diversity_times, 25);
  EXPECT_TRUE(q.fid_singular);
  // Draws always fit in the evaluated rows.
  for (int64_t n = 20; n < 700; ++n) {
    const ProtocolSettings s = ComputeProtocolSettings(n, 1, 32);
    EXPECT_LE(s.diversity_times, s.n_evaluated) << n;
    EXPECT_GE(s.n_blocks, 10) << n;
  }
}

TEST(ProtocolSettings, RejectsEachRule) {
  EXPECT_THROW(ComputeProtocolSettings(19, 1, 32), InputError);
  EXPECT_THROW(ComputeProtocolSettings(50, 0, 32), InputError);
  EXPECT_THROW(ComputeProtocolSettings(50, 1, 0), InputError);
  EXPECT_THROW(ComputeProtocolSettings(50, 1, 32, 0), InputError);
  EXPECT_NO_THROW(ComputeProtocolSettings(10, 2, 32));  // 20 samples
}

}  // namespace
}  // namespace comand::eval
