#include "pipeline/core/text/pos.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace comand::text {
namespace {

int Pos(const std::string& word, const std::string& tag) {
  return PosIndex(Token{word, tag});
}

TEST(PosIndex, MapsTags) {
  EXPECT_EQ(Pos("kicks", "VERB"), 0);
  EXPECT_EQ(Pos("man", "NOUN"), 1);
  EXPECT_EQ(Pos("a", "DET"), 2);
  EXPECT_EQ(Pos("with", "ADP"), 3);
  EXPECT_EQ(Pos("two", "NUM"), 4);
  EXPECT_EQ(Pos("is", "AUX"), 5);
  EXPECT_EQ(Pos("someone", "PRON"), 6);
  EXPECT_EQ(Pos("high", "ADJ"), 7);
  EXPECT_EQ(Pos("then", "ADV"), 8);
  EXPECT_EQ(Pos("or", "CCONJ"), 14);
  EXPECT_EQ(Pos("to", "PART"), 14);
  EXPECT_EQ(Pos("sos", "OTHER"), 14);
  EXPECT_EQ(Pos("man", "noun"), 14);  // tags compare exactly
}

TEST(PosIndex, WordListsOverrideTags) {
  for (const char* w : {"left",
                        "right",
                        "clockwise",
                        "counterclockwise",
                        "anticlockwise",
                        "forward",
                        "back",
                        "backward",
                        "up",
                        "down",
                        "straight",
                        "curve"}) {
    EXPECT_EQ(Pos(w, "ADV"), 9) << w;
  }
  for (const char* w : {"arm",
                        "chin",
                        "foot",
                        "feet",
                        "face",
                        "hand",
                        "mouth",
                        "leg",
                        "waist",
                        "eye",
                        "knee",
                        "shoulder",
                        "thigh"}) {
    EXPECT_EQ(Pos(w, "NOUN"), 10) << w;
  }
  for (const char* w : {"stair",
                        "dumbbell",
                        "chair",
                        "window",
                        "floor",
                        "car",
                        "ball",
                        "handrail",
                        "baseball",
                        "basketball"}) {
    EXPECT_EQ(Pos(w, "NOUN"), 11) << w;
  }
  for (const char* w :
       {"walk",    "run",    "swing",  "pick",  "bring",   "kick", "put",
        "squat",   "throw",  "hop",    "dance", "jump",    "turn", "stumble",
        "stop",    "sit",    "lift",   "lower", "raise",   "wash", "stand",
        "kneel",   "stroll", "rub",    "bend",  "balance", "flap", "jog",
        "shuffle", "lean",   "rotate", "spin",  "spread",  "climb"}) {
    EXPECT_EQ(Pos(w, "VERB"), 12) << w;
  }
  for (const char* w : {"slowly",
                        "carefully",
                        "fast",
                        "careful",
                        "slow",
                        "quickly",
                        "happy",
                        "angry",
                        "sad",
                        "happily",
                        "angrily",
                        "sadly"}) {
    EXPECT_EQ(Pos(w, "ADV"), 13) << w;
  }
  // A list word wins whatever its tag, even an unknown one.
  EXPECT_EQ(Pos("kick", "NOUN"), 12);
  EXPECT_EQ(Pos("left", "X"), 9);
  // Close but not listed: the tag decides.
  EXPECT_EQ(Pos("walks", "VERB"), 0);
  EXPECT_EQ(Pos("hands", "NOUN"), 1);
}

TEST(PosClassName, Names) {
  EXPECT_STREQ(PosClassName(0), "VERB");
  EXPECT_STREQ(PosClassName(9), "Loc_VIP");
  EXPECT_STREQ(PosClassName(13), "Desc_VIP");
  EXPECT_STREQ(PosClassName(14), "OTHER");
}

std::vector<Token> Tokens(int n) {
  std::vector<Token> t;
  for (int i = 0; i < n; ++i)
    t.push_back(Token{"w" + std::to_string(i), "NOUN"});
  return t;
}

TEST(MakeEvaluatorTokens, WrapsAndPads) {
  const std::vector<Token> tokens = {
      {"a", "DET"}, {"man", "NOUN"}, {"kick", "VERB"}};
  const EvaluatorTokens e = MakeEvaluatorTokens(tokens);
  EXPECT_EQ(e.length, 5);
  ASSERT_EQ(e.words.size(), 22u);
  ASSERT_EQ(e.pos.size(), 22u);
  EXPECT_EQ(e.words[0], "sos");
  EXPECT_EQ(e.words[1], "a");
  EXPECT_EQ(e.words[3], "kick");
  EXPECT_EQ(e.words[4], "eos");
  EXPECT_EQ(e.words[5], "unk");
  EXPECT_EQ(e.words[21], "unk");
  EXPECT_EQ(e.pos,
            (std::vector<int>{14, 2,  1,  12, 14, 14, 14, 14, 14, 14, 14,
                              14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14}));
}

TEST(MakeEvaluatorTokens, EmptyCaption) {
  const EvaluatorTokens e = MakeEvaluatorTokens({});
  EXPECT_EQ(e.length, 2);
  EXPECT_EQ(e.words[0], "sos");
  EXPECT_EQ(e.words[1], "eos");
  EXPECT_EQ(e.words.size(), 22u);
}

TEST(MakeEvaluatorTokens, CropsToTwentyTokens) {
  const EvaluatorTokens e19 = MakeEvaluatorTokens(Tokens(19));
  EXPECT_EQ(e19.length, 21);
  EXPECT_EQ(e19.words[20], "eos");
  EXPECT_EQ(e19.words[21], "unk");
  const EvaluatorTokens e20 = MakeEvaluatorTokens(Tokens(20));
  EXPECT_EQ(e20.length, 22);
  EXPECT_EQ(e20.words[20], "w19");
  EXPECT_EQ(e20.words[21], "eos");
  const EvaluatorTokens e25 = MakeEvaluatorTokens(Tokens(25));
  EXPECT_EQ(e25.length, 22);
  ASSERT_EQ(e25.words.size(), 22u);
  EXPECT_EQ(e25.words[0], "sos");
  EXPECT_EQ(e25.words[20], "w19");
  EXPECT_EQ(e25.words[21], "eos");
  EXPECT_EQ(e25.pos[20], 1);
  EXPECT_EQ(e25.pos[21], 14);
  // Another maximum length.
  const EvaluatorTokens e5 = MakeEvaluatorTokens(Tokens(7), nullptr, 5);
  EXPECT_EQ(e5.length, 7);
  EXPECT_EQ(e5.words.size(), 7u);
  EXPECT_EQ(e5.words[5], "w4");
}

}  // namespace
}  // namespace comand::text
