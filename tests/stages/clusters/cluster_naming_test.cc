#include "stages/clusters/cluster_naming.h"

#include <gtest/gtest.h>

namespace comand::clusters {
namespace {

TEST(ClusterNaming, NamesVerbSideAndBodyPartWithSuffixesForDuplicates) {
  const std::vector<std::string> kick = {
      "a/DET person/NOUN kick/VERB with/ADP the/DET left/ADJ leg/NOUN"};
  const std::vector<std::string> wave = {
      "someone/PRON wave/VERB the/DET right/ADJ hand/NOUN"};
  const std::vector<std::string> walk = {
      "a/DET man/NOUN walk/VERB forward/ADV"};
  const std::vector<std::string> mixed1 = {"a/DET person/NOUN jump/VERB"};
  const std::vector<std::string> mixed2 = {"a/DET person/NOUN squat/VERB"};
  const std::vector<std::string> mixed3 = {"a/DET person/NOUN punch/VERB"};
  std::vector<int32_t> assignment;
  std::vector<const std::vector<std::string>*> captions;
  auto add = [&](int cluster, const std::vector<std::string>* c, int times) {
    for (int i = 0; i < times; ++i) {
      assignment.push_back(cluster);
      captions.push_back(c);
    }
  };
  add(0, &kick, 10);
  add(1, &wave, 10);
  add(2, &walk, 10);
  add(3, &walk, 10);
  add(4, &mixed1, 3);
  add(4, &mixed2, 3);
  add(4, &mixed3, 3);
  add(0, &walk, 2);  // a little noise in the kick cluster
  const std::vector<ClusterName> n = NameClusters(assignment, 5, captions);
  EXPECT_EQ(n[0].name, "kick left leg");
  EXPECT_FALSE(n[0].mixed);
  EXPECT_EQ(n[1].name, "wave right hand");
  EXPECT_EQ(n[2].name, "walk");
  EXPECT_EQ(n[3].name, "walk-2");
  EXPECT_TRUE(n[4].mixed);
  EXPECT_EQ(n[0].top_words.front(), "kick");
  for (const auto& name : n) EXPECT_LE(name.top_words.size(), 5u);
}

// The verb most of a motion's captions use names the cluster, not a synonym
// one caption uses, although every window has both in some caption.
TEST(ClusterNaming, TheVerbOfMostCaptionsWinsOverASynonym) {
  const std::vector<std::string> bow = {
      "a/DET person/NOUN bow/VERB energetically/ADV",
      "an/DET energetic/ADJ person/NOUN bow/VERB from/ADP the/DET waist/NOUN",
      "someone/PRON bend/VERB forward/ADV in/ADP a/DET bow/NOUN"};
  const std::vector<std::string> walk = {"a/DET man/NOUN walk/VERB"};
  std::vector<int32_t> assignment;
  std::vector<const std::vector<std::string>*> captions;
  for (int i = 0; i < 10; ++i) {
    assignment.push_back(i % 2);
    captions.push_back(i % 2 ? &walk : &bow);
  }
  const std::vector<ClusterName> n = NameClusters(assignment, 2, captions);
  EXPECT_EQ(n[0].name, "bow");
  EXPECT_FALSE(n[0].mixed);
  EXPECT_EQ(n[1].name, "walk");
}

}  // namespace
}  // namespace comand::clusters
