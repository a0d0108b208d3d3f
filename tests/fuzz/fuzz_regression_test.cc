// Runs every committed fuzz finding (tests/fuzz/regressions/<target>/) through
// the parser call of its fuzz target. A file named "parses-..." must be
// accepted, "rejects-..." must raise InputError; any other exception, a
// crash or a sanitizer report fails the test.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <sstream>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/text/captions.h"
#include "tests/fuzz/fuzz_targets.h"

namespace comand::fuzz {
namespace {
namespace fs = std::filesystem;

struct Target {
  const char* name;  // folder under regressions/, fuzz_<name>.cc
  Outcome (*run)(const std::string& input);
};

const Target kTargets[] = {
    {"npy", FuzzNpy},
    {"bvh", FuzzBvh},
    {"bvh_gzip", FuzzBvhGzip},
    {"captions", FuzzCaptions},
    {"captions_tsv", FuzzCaptionsTsv},
    {"config", FuzzConfig},
    {"timeline", FuzzTimeline},
    {"word_vectors", FuzzWordVectors},
    {"word_vectors_json", FuzzWordVectorsJson},
    {"hdf5_reader", FuzzHdf5Reader},
};

// Names the parameter in test output ("GetParam() = npy").
void PrintTo(const Target& target, std::ostream* os) { *os << target.name; }

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

class FuzzRegressionTest : public ::testing::TestWithParam<Target> {};

TEST_P(FuzzRegressionTest, InputsGiveTheirNamedOutcome) {
  const fs::path dir = fs::path(COMAND_FUZZ_REGRESSIONS) / GetParam().name;
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no findings for this target";
  std::vector<fs::path> inputs;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file()) inputs.push_back(entry.path());
  }
  std::sort(inputs.begin(), inputs.end());
  for (const fs::path& input : inputs) {
    const std::string name = input.filename().string();
    const bool parses = name.rfind("parses-", 0) == 0;
    ASSERT_TRUE(parses || name.rfind("rejects-", 0) == 0)
        << name << ": expected a name starting with parses- or rejects-";
    Outcome outcome = Outcome::kRejected;
    EXPECT_NO_THROW(outcome = GetParam().run(ReadBytes(input))) << name;
    EXPECT_STREQ(OutcomeName(outcome),
                 OutcomeName(parses ? Outcome::kParsed : Outcome::kRejected))
        << name;
  }
}

// The finding of regressions/captions/ is undefined behaviour that only
// clang's -fsanitize=undefined reports (gcc leaves float-cast-overflow out):
// check the clamped frames themselves.
TEST(FuzzFindings, FrameRangeClampsTimesPastTheIntRange) {
  text::Caption caption;
  caption.start = 1e300;
  caption.end = 1e301;
  EXPECT_EQ(text::FrameRange(caption),
            std::make_pair(std::numeric_limits<int>::max(),
                           std::numeric_limits<int>::max()));
}

// "bvh_gzip" -> "BvhGzip": test names have no underscores.
std::string TestName(const ::testing::TestParamInfo<Target>& info) {
  std::string name;
  bool upper = true;
  for (const char* c = info.param.name; *c != '\0'; ++c) {
    if (*c == '_') {
      upper = true;
      continue;
    }
    name += upper ? static_cast<char>(std::toupper(*c)) : *c;
    upper = false;
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Targets,
                         FuzzRegressionTest,
                         ::testing::ValuesIn(kTargets),
                         TestName);

}  // namespace
}  // namespace comand::fuzz
