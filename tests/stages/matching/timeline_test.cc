#include "stages/matching/timeline.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/json_io.h"
#include "tests/testing/test_util.h"

namespace comand::matching {
namespace {

// Cluster ids 0..5; "jump" is shared on purpose (a hand-edited table).
const std::vector<std::string> kNames = {
    "kick", "walk", "walk-2", "wave right hand", "jump", "jump"};

// The kinds and values of all slots as text: "c0 c0 _ t0 ...".
std::string Slots(const Timeline& t) {
  std::string s;
  for (const TimelineSlot& slot : t.slots) {
    if (!s.empty()) s += ' ';
    if (slot.kind == SlotKind::kBlank) s += '_';
    if (slot.kind == SlotKind::kCluster) s += "c" + std::to_string(slot.value);
    if (slot.kind == SlotKind::kText) s += "t" + std::to_string(slot.value);
  }
  return s;
}

// Parses `spec`, expecting an InputError; returns it.
InputError ErrorOf(const std::string& spec) {
  try {
    ParseTimeline(spec, kNames);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << spec;
  return InputError("", "", "");
}

TEST(ParseTimeline, Nominal) {
  const Timeline t = ParseTimeline(
      "kick@0-2,cluster:1@2-3,\"a man waves\"@3-5,blank@5-6", kNames);
  EXPECT_EQ(t.seconds(), 6);
  EXPECT_EQ(Slots(t), "c0 c0 c1 t0 t0 _");
  ASSERT_EQ(t.texts.size(), 1u);
  EXPECT_EQ(t.texts[0], "a man waves");
  ASSERT_EQ(t.segments.size(), 4u);
  EXPECT_EQ(t.segments[2].kind, SlotKind::kText);
  EXPECT_EQ(t.segments[2].start, 3);
  EXPECT_EQ(t.segments[2].end, 5);
  EXPECT_EQ(t.segments[2].item, 3);
  EXPECT_EQ(t.slots[4].segment, 2);
}

TEST(ParseTimeline, NamesWithSpacesAndSuffixes) {
  const Timeline t =
      ParseTimeline(" wave right hand @0-1 , walk-2@1-2,walk@2-3", kNames);
  EXPECT_EQ(Slots(t), "c3 c2 c1");
}

TEST(ParseTimeline, RoundsHalfUp) {
  EXPECT_EQ(ParseTimeline("kick@0.5-2.49", kNames).seconds(), 2);
  EXPECT_EQ(Slots(ParseTimeline("kick@0.5-2.49", kNames)), "_ c0");
  EXPECT_EQ(Slots(ParseTimeline("kick@0.49-2.5", kNames)), "c0 c0 c0");
  EXPECT_EQ(Slots(ParseTimeline("kick@1.5-3.5", kNames)), "_ _ c0 c0");
  // Exactly on the digits: 0.4999999999999999999 stays below one half.
  EXPECT_EQ(Slots(ParseTimeline("kick@0.4999999999999999999-1", kNames)), "c0");
}

TEST(ParseTimeline, GapsAreBlankAndOrderIsFree) {
  const Timeline t =
      ParseTimeline("\"second\"@6-7,kick@2-3,\"first\"@4-5", kNames);
  EXPECT_EQ(Slots(t), "_ _ c0 _ t0 _ t1");
  EXPECT_EQ(t.texts, (std::vector<std::string>{"first", "second"}));
  ASSERT_EQ(t.segments.size(), 6u);
  EXPECT_EQ(t.segments[0].item, 0);  // the leading gap
  EXPECT_EQ(t.segments[1].item, 2);
  EXPECT_EQ(t.segments[5].item, 1);
}

TEST(ParseTimeline, SameClusterTwiceIsTwoSegments) {
  const Timeline t = ParseTimeline("kick@0-1,kick@1-2", kNames);
  EXPECT_EQ(Slots(t), "c0 c0");
  ASSERT_EQ(t.segments.size(), 2u);
  EXPECT_NE(t.slots[0].segment, t.slots[1].segment);
}

TEST(ParseTimeline, QuotedTextWithCommasAndEscapes) {
  const Timeline t = ParseTimeline(
      "\"he says \\\"hi\\\", then, waves\" @ 0-2,\"back\\\\slash \\n\"@2-3",
      kNames);
  ASSERT_EQ(t.texts.size(), 2u);
  EXPECT_EQ(t.texts[0], "he says \"hi\", then, waves");
  EXPECT_EQ(t.texts[1], "back\\slash \\n");
  EXPECT_EQ(Slots(t), "t0 t0 t1");
}

TEST(ParseTimeline, TouchingItemsAreFine) {
  EXPECT_EQ(Slots(ParseTimeline("kick@0-1.5,walk@1.5-3", kNames)), "c0 c0 c1");
}

TEST(ParseTimeline, ErrorNamesSpecItemAndProblem) {
  const InputError e = ErrorOf("kick@0-2,walk@3-2");
  EXPECT_EQ(e.source(), "--timeline 'kick@0-2,walk@3-2'");
  EXPECT_EQ(e.field(), "item 2 'walk@3-2'");
  EXPECT_EQ(e.problem(), "END must be greater than START, got 3-2");
  EXPECT_EQ(std::string(e.what()),
            "--timeline 'kick@0-2,walk@3-2': item 2 'walk@3-2': END must be "
            "greater than START, got 3-2");
}

TEST(ParseTimeline, RejectsOverlap) {
  const InputError e = ErrorOf("kick@0-2,walk@1-3");
  EXPECT_EQ(e.field(), "item 2 'walk@1-3'");
  EXPECT_EQ(e.problem(), "overlaps item 1 'kick@0-2'");
  // Listed the other way round: still the later item is named.
  EXPECT_EQ(ErrorOf("walk@1-3,kick@0-2").field(), "item 2 'kick@0-2'");
  // Overlap as written counts even when the rounded seconds do not collide.
  EXPECT_EQ(ErrorOf("kick@0-1.4,walk@1.3-2").problem(),
            "overlaps item 1 'kick@0-1.4'");
  // Contained and identical items overlap too.
  EXPECT_EQ(ErrorOf("kick@0-10,walk@3-4").field(), "item 2 'walk@3-4'");
  EXPECT_EQ(ErrorOf("kick@0-1,kick@0-1").field(), "item 2 'kick@0-1'");
}

TEST(ParseTimeline, RejectsZeroRoundedLength) {
  const InputError e = ErrorOf("kick@1.2-1.4");
  EXPECT_EQ(e.field(), "item 1 'kick@1.2-1.4'");
  EXPECT_EQ(e.problem(),
            "rounds to zero length: START and END both round to 1 s (one "
            "latent per second)");
}

TEST(ParseTimeline, RejectsNegativeTimes) {
  EXPECT_EQ(ErrorOf("kick@-1-2").problem(),
            "negative time: times count seconds from 0");
  EXPECT_EQ(ErrorOf("kick@0-1,walk@2--3").field(), "item 2 'walk@2--3'");
  EXPECT_EQ(ErrorOf("kick@-0.2-1").problem(),
            "negative time: times count seconds from 0");
}

TEST(ParseTimeline, RejectsEndNotAfterStart) {
  EXPECT_EQ(ErrorOf("kick@2-2").problem(),
            "END must be greater than START, got 2-2");
  EXPECT_EQ(ErrorOf("kick@2.5-2.4").problem(),
            "END must be greater than START, got 2.5-2.4");
}

TEST(ParseTimeline, RejectsUnterminatedQuote) {
  const InputError e = ErrorOf("kick@0-1,\"a man, waving@1-2");
  EXPECT_EQ(e.field(), "item 2 '\"a man, waving@1-2'");
  EXPECT_EQ(e.problem(), "unterminated quoted text: expected a closing \"");
  EXPECT_EQ(ErrorOf("\"ends in escape\\\"@0-1").problem(),
            "unterminated quoted text: expected a closing \"");
}

TEST(ParseTimeline, RejectsEmptySpecAndItems) {
  const InputError e = ErrorOf("");
  EXPECT_EQ(e.source(), "--timeline ''");
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(e.problem(), "empty timeline: expected ACTION@START-END,...");
  EXPECT_EQ(ErrorOf("  ").problem(),
            "empty timeline: expected ACTION@START-END,...");
  EXPECT_EQ(ErrorOf("kick@0-1,,walk@1-2").field(), "item 2 ''");
  EXPECT_EQ(ErrorOf("kick@0-1,").problem(), "empty item");
  EXPECT_EQ(ErrorOf("\"\"@0-1").problem(), "empty quoted text");
}

TEST(ParseTimeline, RejectsMalformedItems) {
  EXPECT_EQ(ErrorOf("kick").problem(), "expected ACTION@START-END (no '@')");
  EXPECT_EQ(ErrorOf("@0-1").problem(), "missing ACTION before '@'");
  EXPECT_EQ(ErrorOf("kick@0").problem(),
            "expected START-END in seconds after '@' (e.g. 0-2.5), got '0'");
  EXPECT_EQ(ErrorOf("kick@a-b").field(), "item 1 'kick@a-b'");
  EXPECT_EQ(ErrorOf("kick@1e1-2e1").field(), "item 1 'kick@1e1-2e1'");
  EXPECT_EQ(ErrorOf("kick@0-1 x").field(), "item 1 'kick@0-1 x'");
  EXPECT_EQ(ErrorOf("\"text\"x@0-1").problem(),
            "expected @START-END after the quoted text");
  EXPECT_EQ(ErrorOf("kick@0-3601").problem(),
            "END is past the longest timeline, 3600 s");
}

TEST(ParseTimeline, RejectsClusterIdOutOfRange) {
  const InputError e = ErrorOf("cluster:99@0-1");
  EXPECT_EQ(e.field(), "item 1 'cluster:99@0-1'");
  EXPECT_EQ(e.problem(),
            "cluster id 99 out of range: the cluster table has 6 clusters "
            "(ids 0-5)");
  EXPECT_EQ(ErrorOf("cluster:6@0-1").field(), "item 1 'cluster:6@0-1'");
  EXPECT_EQ(ErrorOf("cluster:-1@0-1").problem(),
            "expected cluster:ID with ID a whole number, got 'cluster:-1'");
  EXPECT_EQ(ErrorOf("cluster:x@0-1").problem(),
            "expected cluster:ID with ID a whole number, got 'cluster:x'");
  EXPECT_EQ(Slots(ParseTimeline("cluster:5@0-1", kNames)), "c5");
}

TEST(ParseTimeline, UnknownNameListsTheNames) {
  const InputError e = ErrorOf("kick@0-1,kik@1-2");
  EXPECT_EQ(e.field(), "item 2 'kik@1-2'");
  EXPECT_EQ(e.problem(),
            "unknown action 'kik': not blank, cluster:ID, a quoted text or a "
            "cluster name; the cluster names are 'kick', 'walk', 'walk-2', "
            "'wave right hand', 'jump', 'jump'");
  // Names match exactly.
  EXPECT_EQ(ErrorOf("Kick@0-1").field(), "item 1 'Kick@0-1'");
}

TEST(ParseTimeline, AmbiguousNameListsTheIds) {
  EXPECT_EQ(ErrorOf("jump@0-1").problem(),
            "ambiguous cluster name 'jump': clusters 4, 5 share it; write "
            "cluster:ID");
}

TEST(ReadClusterNames, Nominal) {
  const std::string path = comand::testing::TestDir() + "/report.json";
  Json j = {{"k", 3},
            {"clusters",
             {{{"id", 1}, {"name", "walk"}, {"size", 4}},
              {{"id", 0}, {"name", "kick"}, {"size", 2}},
              {{"id", 2}, {"name", "walk-2"}, {"size", 9}}}}};
  WriteJson(path, j);
  EXPECT_EQ(ReadClusterNames(path),
            (std::vector<std::string>{"kick", "walk", "walk-2"}));
  j["clusters"][2]["id"] = 1;
  WriteJson(path, j);
  try {
    ReadClusterNames(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_EQ(e.field(), "clusters[2].id");
    EXPECT_EQ(e.problem(), "expected each id of 0-2 once, got 1");
  }
  j["clusters"][2]["id"] = 2;
  j["clusters"][2]["name"] = 7;
  WriteJson(path, j);
  EXPECT_THROW(ReadClusterNames(path), InputError);
  WriteJson(path, Json{{"k", 3}});
  EXPECT_THROW(ReadClusterNames(path), InputError);
}

}  // namespace
}  // namespace comand::matching
