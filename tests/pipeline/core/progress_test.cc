#include <gtest/gtest.h>

#include "pipeline/core/logging.h"

namespace comand {
namespace {

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(FormatDuration(4.25), "4.2 s");
  EXPECT_EQ(FormatDuration(245), "4 min 05 s");
  EXPECT_EQ(FormatDuration(3720), "1 h 02 min");
}

TEST(Progress, CountsAndFinishesOnce) {
  Progress p("test", 10, 0.0);
  for (int i = 0; i < 5; ++i) p.Advance();
  EXPECT_EQ(p.Line().substr(0, 12), "test [5/10] ");
  EXPECT_NE(p.Line().find("items/s"), std::string::npos);
  for (int i = 0; i < 5; ++i) p.Advance();
  EXPECT_EQ(p.Line().find("left"), std::string::npos);  // nothing left
  p.Finish();
  p.Finish();
  EXPECT_GE(p.ElapsedSeconds(), 0.0);
}

}  // namespace
}  // namespace comand
