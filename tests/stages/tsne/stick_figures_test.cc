#include "stages/tsne/stick_figures.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "tests/stages/tsne/png_test_util.h"

namespace comand::tsne {
namespace {

namespace fs = std::filesystem;

using testing::BigEndian32;
using testing::TestDir;

// A three-joint figure: a body and one arm.
RowMatrixXf Figure(float arm) {
  RowMatrixXf j(3, 2);
  j << 0, 0, 0, 1.5f, arm, 1.2f;
  return j;
}

TEST(StickFigures, WritesOnePanelPerFigure) {
  const std::string path = TestDir("StickFigures.Nominal") + "/poses.png";
  WriteStickFiguresPng(path,
                       {Figure(0.5f), Figure(-0.5f), Figure(0.2f)},
                       {{0, 1, 0x404040}, {1, 2, 0x1f77b4}},
                       "three poses",
                       90,
                       150);
  const std::string bytes = ReadFile(path);
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian32(bytes, 16), 3u * 90u);    // width
  EXPECT_EQ(BigEndian32(bytes, 20), 150u + 18u);  // panel + caption strip
  EXPECT_FALSE(fs::exists(TempPathFor(path)));
}

TEST(StickFigures, RejectsBadFiguresAndBones) {
  const std::string dir = TestDir("StickFigures.Rejects");
  EXPECT_THROW(WriteStickFiguresPng(dir + "/a.png", {}, {}, "none"),
               InputError);
  EXPECT_THROW(
      WriteStickFiguresPng(dir + "/b.png", {Figure(0.1f)}, {{0, 3}}, "bone"),
      InputError);
  EXPECT_THROW(WriteStickFiguresPng(
                   dir + "/c.png", {RowMatrixXf::Zero(3, 3)}, {}, "3-d"),
               InputError);
  EXPECT_THROW(WriteStickFiguresPng(
                   dir + "/d.png", {Figure(0.1f)}, {{0, 1}}, "tiny", 10, 10),
               InputError);
  EXPECT_FALSE(fs::exists(dir + "/b.png"));
}

}  // namespace
}  // namespace comand::tsne
