#include "pipeline/core/mocap/bvh.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "tests/testing/test_util.h"

namespace comand::mocap {
namespace {

// Two joints, 9 channels, 3 frames; line numbers are fixed (see the tests).
std::string SmallBvh(const std::string& frames_header = "Frames: 3",
                     const std::string& spine_channels =
                         "CHANNELS 3 Zrotation Xrotation Yrotation",
                     const std::string& frame1 = "0.1 0.2 0.3 4 5 6 7 8 9",
                     const std::string& frame2 = "-1 -2 -3 40 50 60 70 80 90") {
  return "HIERARCHY\n"       // 1
         "ROOT Hips\n"       // 2
         "{\n"               // 3
         "  OFFSET 0 0 0\n"  // 4
         "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
         "Yrotation\n"          // 5
         "  JOINT Spine\n"      // 6
         "  {\n"                // 7
         "    OFFSET 0 10 0\n"  // 8
         "    " +
         spine_channels +
         "\n"                    // 9
         "    End Site\n"        // 10
         "    {\n"               // 11
         "      OFFSET 0 5 0\n"  // 12
         "    }\n"               // 13
         "  }\n"                 // 14
         "}\n"                   // 15
         "MOTION\n"              // 16
         + frames_header +
         "\n"                       // 17
         "Frame Time: 0.0333333\n"  // 18
         "1 2 3 10 20 30 1 2 3\n"   // 19
         + frame1 + "\n"            // 20
         + frame2 + "\n";           // 21
}

std::string ParseError(const std::string& text) {
  try {
    ParseBvh(text, "t.bvh");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

std::string ReplaceAll(std::string s,
                       const std::string& from,
                       const std::string& to) {
  for (size_t pos = s.find(from); pos != std::string::npos;
       pos = s.find(from, pos + to.size())) {
    s.replace(pos, from.size(), to);
  }
  return s;
}

TEST(ParseBvh, Nominal) {
  const BvhClip clip = ParseBvh(SmallBvh(), "t.bvh");
  ASSERT_EQ(clip.joints.size(), 2u);
  EXPECT_EQ(clip.joints[0].name, "Hips");
  EXPECT_EQ(clip.joints[0].parent, -1);
  EXPECT_EQ(clip.joints[1].name, "Spine");
  EXPECT_EQ(clip.joints[1].parent, 0);
  EXPECT_EQ(clip.joints[1].first_channel, 6);
  EXPECT_EQ(clip.joints[1].offset, Eigen::Vector3d(0, 10, 0));
  EXPECT_TRUE(clip.joints[1].has_end_site);
  EXPECT_EQ(clip.joints[1].end_site, Eigen::Vector3d(0, 5, 0));
  ASSERT_EQ(clip.joints[0].channels.size(), 6u);
  EXPECT_EQ(clip.joints[0].channels[3], BvhChannel::kZrotation);
  EXPECT_EQ(clip.joints[1].channels[2], BvhChannel::kYrotation);
  EXPECT_DOUBLE_EQ(clip.frame_time, 0.0333333);
  ASSERT_EQ(clip.NumFrames(), 3);
  ASSERT_EQ(clip.NumChannels(), 9);
  // Row-major, non-square: (0, 1) is the second value of frame 0.
  EXPECT_EQ(clip.channels(0, 1), 2.0);
  EXPECT_EQ(clip.channels.data()[1], 2.0);
  EXPECT_EQ(clip.channels(1, 0), 0.1);
  EXPECT_EQ(clip.channels(2, 8), 90.0);
  EXPECT_EQ(clip.FindJoint("Spine"), 1);
  EXPECT_EQ(clip.FindJoint("Chest"), -1);
}

TEST(ParseBvh, IgnoresWhitespaceStyle) {
  const BvhClip reference = ParseBvh(SmallBvh(), "t.bvh");
  // Tabs for indentation, trailing blanks, CRLF, blank lines at the end, and
  // a leading '+' on a number.
  std::string text = ReplaceAll(SmallBvh(), "  ", "\t");
  text = ReplaceAll(text, "\n", " \t\r\n");
  text = ReplaceAll(text, "0.1 0.2", "+0.1\t0.2");
  text += "\r\n\r\n";
  const BvhClip clip = ParseBvh(text, "t.bvh");
  ASSERT_EQ(clip.joints.size(), reference.joints.size());
  EXPECT_EQ(clip.joints[1].name, "Spine");
  EXPECT_EQ(clip.channels, reference.channels);
  // Colons standing alone and braces glued to words.
  text = ReplaceAll(SmallBvh(), "Frames:", "Frames :");
  text = ReplaceAll(text, "Frame Time:", "Frame Time :");
  text = ReplaceAll(text, "\n  {\n", "{");
  EXPECT_EQ(ParseBvh(text, "t.bvh").channels, reference.channels);
}

TEST(ParseBvh, ThrowsOnTruncatedFrame) {
  EXPECT_EQ(ParseError(SmallBvh("Frames: 3",
                                "CHANNELS 3 Zrotation Xrotation Yrotation",
                                "1 2 3 4 5")),
            "t.bvh:20: frame 1: expected 9 values, got 5");
  // A file cut in the middle of its last frame.
  std::string text = SmallBvh();
  text.resize(text.size() - 12);
  EXPECT_EQ(ParseError(text), "t.bvh:21: frame 2: expected 9 values, got 5");
}

TEST(ParseBvh, ThrowsOnOverlongFrame) {
  EXPECT_EQ(ParseError(SmallBvh("Frames: 3",
                                "CHANNELS 3 Zrotation Xrotation Yrotation",
                                "1 2 3 4 5 6 7 8 9 10")),
            "t.bvh:20: frame 1: expected 9 values, got 10");
}

TEST(ParseBvh, ThrowsOnFrameCountMismatch) {
  EXPECT_EQ(ParseError(SmallBvh("Frames: 4")),
            "t.bvh:17: Frames: header says 4 frames, file has 3");
  EXPECT_EQ(ParseError(SmallBvh("Frames: 2")),
            "t.bvh:17: Frames: header says 2 frames, file has 3");
  // An absurd header must not allocate for it.
  EXPECT_EQ(ParseError(SmallBvh("Frames: 2000000000")),
            "t.bvh:17: Frames: header says 2000000000 frames, file has 3");
}

TEST(ParseBvh, ThrowsOnNonNumericValue) {
  EXPECT_EQ(ParseError(SmallBvh("Frames: 3",
                                "CHANNELS 3 Zrotation Xrotation Yrotation",
                                "0.1 0.2 0.3 4x 5 6 7 8 9")),
            "t.bvh:20: frame 1: value 3 (Hips Zrotation): expected a finite "
            "number, got '4x'");
  EXPECT_EQ(ParseError(SmallBvh("Frames: 3",
                                "CHANNELS 3 Zrotation Xrotation Yrotation",
                                "0.1 0.2 0.3 4 5 6 7 8 9",
                                "1 2 3 4 5 6 7 8 nan")),
            "t.bvh:21: frame 2: value 8 (Spine Yrotation): expected a finite "
            "number, got 'nan'");
  std::string text = ReplaceAll(SmallBvh(), "OFFSET 0 10 0", "OFFSET 0 ten 0");
  EXPECT_EQ(
      ParseError(text),
      "t.bvh:8: joint Spine: OFFSET: expected a finite number, got 'ten'");
  EXPECT_EQ(ParseError(SmallBvh("Frames: three")),
            "t.bvh:17: Frames: expected a frame count >= 0, got 'three'");
  text = ReplaceAll(SmallBvh(), "Frame Time: 0.0333333", "Frame Time: 0");
  EXPECT_EQ(ParseError(text),
            "t.bvh:18: Frame Time: expected seconds per frame > 0, got '0'");
}

TEST(ParseBvh, ThrowsOnUnknownChannel) {
  EXPECT_EQ(ParseError(SmallBvh("Frames: 3",
                                "CHANNELS 3 Zrotation Wrotation Yrotation")),
            "t.bvh:9: joint Spine: unknown channel 'Wrotation' (expected "
            "Xposition, Yposition, "
            "Zposition, Xrotation, Yrotation or Zrotation)");
  // A count larger than the names listed runs into the next keyword.
  EXPECT_EQ(ParseError(SmallBvh("Frames: 3",
                                "CHANNELS 4 Zrotation Xrotation Yrotation")),
            "t.bvh:10: joint Spine: unknown channel 'End' (expected Xposition, "
            "Yposition, "
            "Zposition, Xrotation, Yrotation or Zrotation)");
  EXPECT_EQ(ParseError(SmallBvh("Frames: 3",
                                "CHANNELS 3 Zrotation Zrotation Yrotation")),
            "t.bvh:9: joint Spine: channel 'Zrotation' listed twice");
}

TEST(ParseBvh, ThrowsOnMissingMotion) {
  std::string text = SmallBvh();
  text.resize(text.find("MOTION"));
  EXPECT_EQ(ParseError(text), "t.bvh:15: MOTION: missing MOTION section");
  EXPECT_EQ(ParseError(ReplaceAll(SmallBvh(), "MOTION", "MOTON")),
            "t.bvh:16: HIERARCHY: expected 'ROOT' or 'MOTION', got 'MOTON'");
  EXPECT_EQ(ParseError(""),
            "t.bvh:1: HIERARCHY: expected 'HIERARCHY', got end of file");
}

TEST(ParseBvh, ThrowsOnBadNesting) {
  // A missing '}' after the End Site: the joint swallows the hierarchy's end.
  std::string text = ReplaceAll(SmallBvh(), "    }\n  }\n}\n", "    }\n  }\n");
  EXPECT_EQ(ParseError(text),
            "t.bvh:15: joint Hips: expected OFFSET, CHANNELS, JOINT, End Site "
            "or '}', got 'MOTION'");
  text = ReplaceAll(SmallBvh(), "  }\n}\n", "  }\n}\n}\n");
  EXPECT_EQ(ParseError(text), "t.bvh:16: HIERARCHY: unmatched '}'");
  text = ReplaceAll(SmallBvh(), "  JOINT Spine\n  {\n", "  JOINT Spine\n");
  EXPECT_EQ(ParseError(text),
            "t.bvh:7: joint Spine: expected '{', got 'OFFSET'");
  text = ReplaceAll(SmallBvh(), "    OFFSET 0 10 0\n", "");
  EXPECT_EQ(ParseError(text), "t.bvh:13: joint Spine: missing OFFSET");
  text = ReplaceAll(SmallBvh(), "JOINT Spine", "JOINT Hips");
  EXPECT_EQ(ParseError(text), "t.bvh:6: joint Hips: joint name used twice");
}

TEST(ReadBvh, GzipAndPlainGiveTheSameClip) {
  const std::string gz = testing::SharedPath(
      "data/bandai/dataset-1/data/dataset-1_walk_normal_001.bvh.gz");
  const std::string plain =
      testing::TestDir() + "/dataset-1_walk_normal_001.bvh";
  WriteFileAtomic(plain, ReadFile(gz));
  const BvhClip a = ReadBvh(gz);
  const BvhClip b = ReadBvh(plain);
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t j = 0; j < a.joints.size(); ++j) {
    EXPECT_EQ(a.joints[j].name, b.joints[j].name);
    EXPECT_EQ(a.joints[j].offset, b.joints[j].offset);
  }
  EXPECT_EQ(a.frame_time, b.frame_time);
  EXPECT_EQ(a.channels, b.channels);
}

TEST(ReadBvh, ErrorsNameThePath) {
  const std::string path = testing::TestDir() + "/bad.bvh";
  WriteFileAtomic(path, SmallBvh("Frames: 5"));
  try {
    ReadBvh(path);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ":17: Frames: header says 5 frames, file has 3");
  }
}

}  // namespace
}  // namespace comand::mocap
