#include "pipeline/core/synth/captions.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "pipeline/core/synth/curves.h"
#include "pipeline/core/synth/synth.h"

namespace comand::synth {
namespace {

std::string Join(const std::vector<std::string>& tokens) {
  std::string out;
  for (const std::string& t : tokens) out += (out.empty() ? "" : " ") + t;
  return out;
}

TEST(TokenizeCaption, MatchesHumanMl3dExample) {
  EXPECT_EQ(Join(TokenizeCaption("a person kicks with the left leg.")),
            "a/DET person/NOUN kick/VERB with/ADP the/DET left/ADJ leg/NOUN");
}

TEST(TokenizeCaption, ResolvesHomographsAndSides) {
  EXPECT_EQ(Join(TokenizeCaption("someone does squats.")),
            "someone/PRON do/VERB squat/NOUN");
  EXPECT_EQ(Join(TokenizeCaption("a person turns to the left.")),
            "a/DET person/NOUN turn/VERB to/ADP the/DET left/NOUN");
  EXPECT_EQ(Join(TokenizeCaption("someone turns right in place.")),
            "someone/PRON turn/VERB right/ADV in/ADP place/NOUN");
  EXPECT_EQ(
      Join(TokenizeCaption("someone turns to face the opposite direction.")),
      "someone/PRON turn/VERB to/PART face/VERB the/DET opposite/ADJ "
      "direction/NOUN");
  EXPECT_EQ(
      Join(TokenizeCaption("someone does a set of jumping jacks.")),
      "someone/PRON do/VERB a/DET set/NOUN of/ADP jumping/NOUN jack/NOUN");
  EXPECT_EQ(Join(TokenizeCaption("a person does five jumping jacks.")),
            "a/DET person/NOUN do/VERB five/NUM jumping/NOUN jack/NOUN");
  EXPECT_EQ(Join(TokenizeCaption(
                "a person greets someone by waving the right hand.")),
            "a/DET person/NOUN greet/VERB someone/PRON by/ADP wave/VERB "
            "the/DET right/ADJ "
            "hand/NOUN");
}

TEST(IsValidToken, AcceptsOnlyWordSlashKnownTag) {
  EXPECT_TRUE(IsValidToken("walk/VERB"));
  EXPECT_TRUE(IsValidToken("left/ADJ"));
  EXPECT_FALSE(IsValidToken("walk"));
  EXPECT_FALSE(IsValidToken("/VERB"));
  EXPECT_FALSE(IsValidToken("Walk/VERB"));
  EXPECT_FALSE(IsValidToken("walk/AUX"));
  EXPECT_FALSE(IsValidToken("180/NUM"));
  EXPECT_FALSE(IsValidToken("walk/verb"));
}

TEST(CaptionCandidates, EveryVariantTokenisesWithValidTags) {
  // Parameter combinations that switch templates on and off.
  std::vector<SynthParameters> grid;
  for (int reps : {1, 2, 3, 7}) {
    for (double x : {-120.0, 0.5, 1.2, 1.45, 2.8, 3.6, 170.0}) {
      SynthParameters p;
      p.repetitions = reps;
      p.speed_mps = std::abs(x);
      p.turn_rate_dps = x > 100 ? 15.0 : x < 0 ? -15.0 : 0.0;
      p.turn_angle_deg = x;
      p.distance_m = x > 1.3 ? 0.4 : 0.0;
      p.amplitude = x > 1.3 ? 0.4 : 0.3;
      p.variant = x > 1.3   ? "arms_forward"
                  : x > 1.0 ? "hands_at_chest"
                            : "standing_start";
      grid.push_back(p);
    }
  }
  for (Action action : AllActions()) {
    for (const SynthParameters& p : grid) {
      const std::vector<std::string> pool = CaptionCandidates(action, p);
      ASSERT_GE(pool.size(), 3u) << ActionName(action);
      for (const std::string& text : pool) {
        const std::vector<std::string> tokens = TokenizeCaption(text);
        ASSERT_FALSE(tokens.empty()) << text;
        for (const std::string& token : tokens)
          EXPECT_TRUE(IsValidToken(token)) << token;
      }
    }
  }
}

TEST(GenerateOne, CaptionsAreDistinctValidAndMatchTheMotion) {
  for (Action action : AllActions()) {
    for (uint64_t seed = 0; seed < 8; ++seed) {
      const SynthMotion m = GenerateOne(action, seed, SynthOptions());
      ASSERT_EQ(m.captions.size(), 3u);
      std::set<std::string> texts;
      for (const SynthCaption& c : m.captions) {
        EXPECT_FALSE(c.text.empty());
        EXPECT_EQ(c.text.back(), '.');
        EXPECT_FALSE(c.tokens.empty());
        for (const std::string& token : c.tokens)
          EXPECT_TRUE(IsValidToken(token)) << token;
        texts.insert(c.text);
        // A sided action names its side and never the other one.
        const std::string joined = c.JoinedTokens();
        if (action == Action::kKickLeft || action == Action::kWaveLeftHand) {
          EXPECT_NE(joined.find("left/"), std::string::npos) << c.text;
          EXPECT_EQ(joined.find("right/"), std::string::npos) << c.text;
        }
        if (action == Action::kKickRight || action == Action::kWaveRightHand) {
          EXPECT_NE(joined.find("right/"), std::string::npos) << c.text;
          EXPECT_EQ(joined.find("left/"), std::string::npos) << c.text;
        }
      }
      EXPECT_EQ(texts.size(), 3u) << m.name;
    }
  }
}

TEST(PickCaptions, DependsOnlyOnTheGenerator) {
  SynthParameters p;
  Rng a(3), b(3);
  const auto first = PickCaptions(Action::kWalk, p, 3, &a);
  const auto second = PickCaptions(Action::kWalk, p, 3, &b);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(first[i].text, second[i].text);
}

}  // namespace
}  // namespace comand::synth
