#include "pipeline/core/text/captions.h"

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "tests/testing/test_util.h"

namespace comand::text {
namespace {

// The example line of humanml3d-format.md §11.
constexpr const char* kReadmeLine =
    "a man kicks something or someone with his left leg.#a/DET man/NOUN "
    "kick/VERB "
    "something/PRON or/CCONJ someone/PRON with/ADP his/DET left/ADJ "
    "leg/NOUN#0.0#0.0";

// The message of the InputError that `f` throws ("" if none).
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(ParseCaptionLine, Nominal) {
  const Caption c = ParseCaptionLine("t.txt:1", kReadmeLine);
  EXPECT_EQ(c.text, "a man kicks something or someone with his left leg.");
  ASSERT_EQ(c.tokens.size(), 10u);
  EXPECT_EQ(c.tokens[0].word, "a");
  EXPECT_EQ(c.tokens[0].pos, "DET");
  EXPECT_EQ(c.tokens[2].word, "kick");
  EXPECT_EQ(c.tokens[2].pos, "VERB");
  EXPECT_EQ(c.tokens[9].word, "leg");
  EXPECT_EQ(c.tokens[9].pos, "NOUN");
  EXPECT_EQ(c.start, 0.0);
  EXPECT_EQ(c.end, 0.0);
  EXPECT_TRUE(CoversWholeMotion(c));
}

TEST(ParseCaptionLine, ReadsNanTimesAsZero) {
  const Caption c = ParseCaptionLine(
      "t.txt:1", "a man walks.#a/DET man/NOUN walk/VERB#nan#NaN\r");
  EXPECT_EQ(c.start, 0.0);
  EXPECT_EQ(c.end, 0.0);
  EXPECT_TRUE(CoversWholeMotion(c));
  EXPECT_EQ(c.tokens.size(), 3u);
}

TEST(ParseCaptionLine, SubCaptionFrameRange) {
  const Caption c = ParseCaptionLine(
      "t.txt:1", "a man jumps.#a/DET man/NOUN jump/VERB#1.5#3.27");
  EXPECT_EQ(c.start, 1.5);
  EXPECT_EQ(c.end, 3.27);
  EXPECT_FALSE(CoversWholeMotion(c));
  // [int(1.5*20), int(3.27*20)) = [30, 65): 3.27*20 = 65.4 truncates.
  EXPECT_EQ(FrameRange(c), std::make_pair(30, 65));
  EXPECT_EQ(FrameRange(c, 30), std::make_pair(45, 98));
  // 0.09 * 20 is 1.7999999999999998 in double: int() gives 1, as in Python.
  const Caption d = ParseCaptionLine("t.txt:2", "x#x/X#0.09#0.7");
  EXPECT_EQ(FrameRange(d), std::make_pair(1, 14));
}

TEST(ParseCaptionLine, AllowsEmptyTokens) {
  const Caption c = ParseCaptionLine("t.txt:1", "...#  #0#0");
  EXPECT_TRUE(c.tokens.empty());
}

TEST(ParseCaptionLine, RejectsWrongFieldCount) {
  EXPECT_EQ(ErrorOf([] { ParseCaptionLine("t.txt:3", "a man walks#a/DET"); }),
            "t.txt:3: expected 4 '#'-separated fields, got 2");
  EXPECT_EQ(ErrorOf([] { ParseCaptionLine("t.txt:4", "a#b/X#0#0#0"); }),
            "t.txt:4: expected 4 '#'-separated fields, got 5");
}

TEST(ParseCaptionLine, RejectsBadTokens) {
  EXPECT_EQ(ErrorOf([] { ParseCaptionLine("t.txt:5", "a man#a/DET man#0#0"); }),
            "t.txt:5: tokens: token 2 'man' has no '/' (expected word/POS)");
  EXPECT_EQ(
      ErrorOf([] { ParseCaptionLine("t.txt:6", "a man#/DET man/NOUN#0#0"); }),
      "t.txt:6: tokens: token 1 '/DET' has an empty word");
  EXPECT_EQ(
      ErrorOf([] { ParseCaptionLine("t.txt:7", "a man#a/DET man/#0#0"); }),
      "t.txt:7: tokens: token 2 'man/' has an empty POS tag");
}

TEST(ParseCaptionLine, RejectsBadTimesAndEmptyCaption) {
  EXPECT_EQ(ErrorOf([] { ParseCaptionLine("t.txt:8", "a#a/DET#abc#0"); }),
            "t.txt:8: start: expected a number of seconds, got 'abc'");
  EXPECT_EQ(ErrorOf([] { ParseCaptionLine("t.txt:9", "a#a/DET#0#"); }),
            "t.txt:9: end: expected a number of seconds, got ''");
  EXPECT_EQ(
      ErrorOf([] { ParseCaptionLine("t.txt:10", "a#a/DET#-1#0"); }),
      "t.txt:10: start: expected a finite number of seconds >= 0, got '-1'");
  EXPECT_EQ(ErrorOf([] { ParseCaptionLine("t.txt:11", " #a/DET#0#0"); }),
            "t.txt:11: caption: is empty");
}

TEST(ParseTokens, SplitsAtLastSlashAndNamesField) {
  const std::vector<Token> t = ParseTokens("s", "a/DET  1/2/NUM");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].word, "1/2");
  EXPECT_EQ(t[1].pos, "NUM");
  EXPECT_EQ(ErrorOf([] { ParseTokens("f.tsv:2", "a", "tokens_3"); }),
            "f.tsv:2: tokens_3: token 1 'a' has no '/' (expected word/POS)");
}

TEST(ReadCaptionFile, ReportsBadLineAndKeepsOthers) {
  const std::string path = testing::TestDir() + "/000001.txt";
  WriteText(path,
            std::string(kReadmeLine) + "\n" + "broken line without fields\n" +
                "\n" + "a person jumps.#a/DET person/NOUN jump/VERB#1.0#2.0\n");
  std::vector<std::string> errors;
  const std::vector<Caption> captions = ReadCaptionFile(path, &errors);
  ASSERT_EQ(captions.size(), 2u);
  EXPECT_EQ(captions[1].text, "a person jumps.");
  EXPECT_EQ(captions[1].start, 1.0);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], path + ":2: expected 4 '#'-separated fields, got 1");
  // Without an error list the bad line throws.
  EXPECT_EQ(ErrorOf([&] { ReadCaptionFile(path, nullptr); }), errors[0]);
}

TEST(ReadCaptionFile, ThrowsOnMissingFile) {
  const std::string path = testing::TestDir() + "/nope.txt";
  std::vector<std::string> errors;
  EXPECT_THROW(ReadCaptionFile(path, &errors), InputError);
}

TEST(MirrorText, SwapsSidesAndTurnsKeepingCase) {
  EXPECT_EQ(MirrorText("a man kicks with his left leg, then right."),
            "a man kicks with his right leg, then left.");
  EXPECT_EQ(MirrorText("Left hand up; RIGHT foot."),
            "Right hand up; LEFT foot.");
  EXPECT_EQ(MirrorText("turns clockwise, then counterclockwise"),
            "turns counterclockwise, then clockwise");
  EXPECT_EQ(MirrorText("spins counter-clockwise and anticlockwise"),
            "spins clockwise and clockwise");
  EXPECT_EQ(MirrorText("Anti-clockwise"), "Clockwise");
  EXPECT_EQ(MirrorText("a left-hand wave moving leftwards"),
            "a right-hand wave moving rightwards");
  // Only whole words: "bright", "lefty" and "leftover" stay.
  EXPECT_EQ(MirrorText("bright lefty leftover"), "bright lefty leftover");
  EXPECT_EQ(MirrorText("-left- (right)"), "-right- (left)");
}

TEST(MirrorCaption, SwapsTextAndTokenWords) {
  const Caption c = ParseCaptionLine("t.txt:1", kReadmeLine);
  const Caption m = MirrorCaption(c);
  EXPECT_EQ(m.text, "a man kicks something or someone with his right leg.");
  EXPECT_EQ(m.tokens[8].word, "right");
  EXPECT_EQ(m.tokens[8].pos, "ADJ");
  EXPECT_EQ(m.tokens[9].word, "leg");
  const Caption t = MirrorCaption(ParseCaptionLine(
      "t.txt:2", "turns counterclockwise.#turn/VERB counterclockwise/ADV#1#2"));
  EXPECT_EQ(t.text, "turns clockwise.");
  EXPECT_EQ(t.tokens[1].word, "clockwise");
  EXPECT_EQ(t.start, 1.0);
  EXPECT_EQ(t.end, 2.0);
}

TEST(ReadCaptionsTsv, BandaiCaptions) {
  const std::map<std::string, CaptionRow> rows =
      ReadCaptionsTsv(testing::SharedPath("data/bandai/captions.tsv"));
  EXPECT_EQ(rows.size(), 524u);
  const CaptionRow& row =
      rows.at("dataset-2/data/dataset-2_wave-left-hand_normal_007.bvh.gz");
  EXPECT_EQ(row.content, "wave-left-hand");
  EXPECT_EQ(row.style, "normal");
  EXPECT_EQ(row.verb, "wave");
  ASSERT_EQ(row.captions.size(), 3u);
  EXPECT_EQ(row.captions[1].text, "a person waves with the left hand");
  const std::vector<Token>& t = row.captions[1].tokens;
  ASSERT_EQ(t.size(), 7u);
  const std::vector<std::string> words = {
      "a", "person", "wave", "with", "the", "left", "hand"};
  const std::vector<std::string> tags = {
      "DET", "NOUN", "VERB", "ADP", "DET", "ADJ", "NOUN"};
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i].word, words[i]);
    EXPECT_EQ(t[i].pos, tags[i]);
  }
  EXPECT_TRUE(CoversWholeMotion(row.captions[2]));
  EXPECT_EQ(row.captions[2].tokens.size(), 12u);
  EXPECT_EQ(rows.at("dataset-1/data/dataset-1_kick_normal_001.bvh.gz")
                .captions[0]
                .text,
            "a person kicks with the right leg");
}

TEST(ReadCaptionsTsv, RejectsBadRows) {
  const std::string dir = testing::TestDir();
  const std::string header =
      "path\tcontent\tstyle\tverb\tcaption_1\tcaption_2\tcaption_3\ttokens_"
      "1\ttokens_2\ttokens_3\n";
  const std::string good =
      "a.bvh\twalk\tnormal\twalk\ta\tb\tc\ta/DET\tb/X\tc/Y\n";
  WriteText(dir + "/short.tsv", header + good + "b.bvh\twalk\n");
  EXPECT_EQ(ErrorOf([&] { ReadCaptionsTsv(dir + "/short.tsv"); }),
            dir + "/short.tsv:3: expected 10 tab-separated fields, got 2");
  WriteText(dir + "/dup.tsv", header + good + good);
  EXPECT_EQ(ErrorOf([&] { ReadCaptionsTsv(dir + "/dup.tsv"); }),
            dir + "/dup.tsv:3: path: duplicate row for 'a.bvh'");
  WriteText(dir + "/tok.tsv",
            header + "a.bvh\twalk\tnormal\twalk\ta\tb\tc\ta/DET\tb/X\tc\n");
  EXPECT_EQ(
      ErrorOf([&] { ReadCaptionsTsv(dir + "/tok.tsv"); }),
      dir + "/tok.tsv:2: tokens_3: token 1 'c' has no '/' (expected word/POS)");
  WriteText(dir + "/col.tsv", "path\tcontent\n");
  EXPECT_EQ(ErrorOf([&] { ReadCaptionsTsv(dir + "/col.tsv"); }),
            dir + "/col.tsv:1: style: missing column");
}

}  // namespace
}  // namespace comand::text
