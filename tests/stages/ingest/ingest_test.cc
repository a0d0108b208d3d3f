// The ingest stage on all three sources, through the real runner and configs.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/motion/features.h"
#include "pipeline/core/npy_io.h"
#include "pipeline/core/synth/synth.h"
#include "pipeline/engine/registry.h"
#include "pipeline/engine/runner.h"
#include "stages/ingest/motion_store.h"
#include "tests/testing/humanml3d_folder.h"
#include "tests/testing/test_util.h"

namespace comand::stages {
namespace {
namespace fs = std::filesystem;

Json RunIngest(const std::string& config_path,
               const std::string& work,
               std::vector<std::string> sets) {
  const Config config = Config::Load(config_path, sets);
  const Registry registry = DefaultRegistry();
  Runner runner(registry, config, {work, "ingest", {}});
  runner.Run();
  return ReadJson(work + "/ingest/stage.json");
}

std::string Config(const std::string& name) {
  return testing::SourceDir() + "/configs/" + name;
}

TEST(IngestSynthetic, NominalStoresMotionsCaptionsLabelsAndSplits) {
  const std::string work = testing::TestDir();
  const Json j =
      RunIngest(Config("smoke.yaml"),
                work,
                {"ingest.synthetic.num_motions=120", "ingest.mirror=true"});
  const MotionStore s = ReadMotionStore(work + "/ingest/motions.h5");
  ASSERT_EQ(s.motions.size(), 240u);  // 120 originals + 120 mirrors
  EXPECT_EQ(s.source, "synthetic");
  EXPECT_EQ(s.content_names.size(), 12u);
  EXPECT_EQ(j["summary"]["num_skipped"], 0);
  for (const MotionRecord& m : s.motions) {
    EXPECT_EQ(m.features.rows(), m.joints.rows());
    EXPECT_GE(m.features.rows(), 39);
    EXPECT_FALSE(m.captions.empty()) << m.name;
    EXPECT_GE(m.content, 0);
    if (m.mirrored) {
      ASSERT_GE(m.mirror_of, 0);
      const MotionRecord& o = s.motions[m.mirror_of];
      EXPECT_EQ("M" + o.name, m.name);
      EXPECT_EQ(o.split, m.split);  // a mirror shares its original's split
      const std::string& label = s.content_names[o.content];
      if (label == "kick_left") {
        EXPECT_EQ(s.content_names[m.content], "kick_right");
      }
    }
  }
  // Stratified 80/10/10: every action has train motions; some val and test
  // exist.
  EXPECT_FALSE(s.IndicesOf(Split::kVal).empty());
  EXPECT_FALSE(s.IndicesOf(Split::kTest).empty());
  // The joints are the recovered canonical positions: frame 0 at the origin.
  EXPECT_NEAR(s.motions[0].joints(0, 0), 0.0, 1e-6);
  EXPECT_NEAR(s.motions[0].joints(0, 2), 0.0, 1e-6);
  EXPECT_EQ(s.mean.size(), 263);
}

TEST(IngestSynthetic, IdenticalForOneAndTwoThreads) {
  const std::string dir = testing::TestDir();
  RunIngest(Config("smoke.yaml"),
            dir + "/t1",
            {"threads=1", "ingest.synthetic.num_motions=24"});
  RunIngest(Config("smoke.yaml"),
            dir + "/t2",
            {"threads=2", "ingest.synthetic.num_motions=24"});
  EXPECT_EQ(Sha256File(dir + "/t1/ingest/motions.h5"),
            Sha256File(dir + "/t2/ingest/motions.h5"));
}

// A HumanML3D-layout folder written from synthetic motions, with sub-caption
// ranges, mirrored names, split files, Mean/Std and some broken inputs.
class IngestHumanMl3d : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = testing::TestDir();
    root_ = base_ + "/HumanML3D";
    testing::HumanMl3dFolderOptions o;
    o.broken_inputs = true;
    testing::WriteHumanMl3dFolder(root_, o);
  }
  std::string base_, root_;
};

TEST_F(IngestHumanMl3d, ReadsFolderAppliesLoaderRulesAndCountsBadInputs) {
  const std::string work = base_ + "/work";
  const Json j =
      RunIngest(Config("humanml3d.yaml"), work, {"ingest.root=" + root_});
  const MotionStore s = ReadMotionStore(work + "/ingest/motions.h5");
  EXPECT_EQ(j["summary"]["skipped"]["nan"], 1);
  EXPECT_EQ(j["summary"]["skipped"]["too_short"], 1);
  EXPECT_EQ(j["summary"]["skipped"]["bad_input"], 2);  // wrong shape, truncated
  EXPECT_EQ(j["summary"]["num_skipped"], 4);
  EXPECT_EQ(j["summary"]["caption_errors"], 1);
  EXPECT_EQ(j["summary"]["sub_captions_dropped"], 1);
  ASSERT_EQ(s.motions.size(),
            13u);  // 12 whole motions + the 2.5 s sub-caption crop
  int crops = 0;
  for (const MotionRecord& m : s.motions) {
    if (m.name == "A_000000") {
      ++crops;
      EXPECT_EQ(m.features.rows(), 50);
      EXPECT_EQ(m.captions[0].text, "a person walks.");
      EXPECT_EQ(m.split, Split::kTrain);
    }
  }
  EXPECT_EQ(crops, 1);
  EXPECT_EQ(s.IndicesOf(Split::kVal).size(), 2u);
  EXPECT_EQ(s.IndicesOf(Split::kTest).size(), 2u);
  EXPECT_EQ(s.std[5], 1.f);  // Mean/Std from the folder
}

TEST_F(IngestHumanMl3d, FailsPastTheSkippedFraction) {
  const std::string work = base_ + "/work";
  try {
    RunIngest(Config("humanml3d.yaml"),
              work,
              {"ingest.root=" + root_, "ingest.max_skipped_fraction=0.1"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("4 of 16 inputs skipped"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(work + "/ingest/motions.h5"));
  EXPECT_FALSE(fs::exists(work + "/ingest/stage.json"));
}

TEST(IngestBvh, ConvertsBandaiSubsetWithLabelsCaptionsAndSegments) {
  const std::string work = testing::TestDir();
  const Json j = RunIngest(Config("bandai.yaml"),
                           work,
                           {"ingest.root=" + testing::SharedPath("data/bandai"),
                            "ingest.max_motions=40",
                            "ingest.mirror=false"});
  const MotionStore s = ReadMotionStore(work + "/ingest/motions.h5");
  EXPECT_EQ(j["summary"]["inputs"], 40);
  EXPECT_EQ(s.source, "bvh");
  ASSERT_FALSE(s.motions.empty());
  for (const MotionRecord& m : s.motions) {
    EXPECT_LE(m.features.rows(), 196) << m.name;
    EXPECT_GE(m.features.rows(), 40) << m.name;
    ASSERT_GE(m.content, 0) << m.name;
    EXPECT_EQ(m.captions.size(), 3u) << m.name;
  }
  // The first files are dataset-1 bows: content "bow" (prefix stripped), verb
  // "bow".
  EXPECT_EQ(s.content_names[s.motions[0].content], "bow");
  EXPECT_EQ(s.verb_names[s.motions[0].verb], "bow");
  EXPECT_EQ(j["summary"]["captions_generated"], 0);
}

TEST(IngestBvh, SkipsMalformedClipsAndGeneratesCaptionsWithoutTsv) {
  const std::string base = testing::TestDir();
  const std::string root = base + "/mocap";
  fs::create_directories(root + "/data");
  const std::string src =
      testing::SharedPath("data/bandai/dataset-1/data") + "/";
  fs::copy_file(src + "dataset-1_walk_normal_001.bvh.gz",
                root + "/data/walk.bvh.gz");
  std::ofstream(root + "/data/walk.json") << "{\"content\": 3, \"style\": 0}";
  const std::string bvh = ReadFile(src + "dataset-1_walk_normal_001.bvh.gz");
  std::ofstream(root + "/data/cut.bvh", std::ios::binary)
      << bvh.substr(0, bvh.size() / 2);
  std::ofstream(root + "/data/bad.bvh")
      << "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 1 Wposition\n}\n";
  const std::string work = base + "/work";
  const Json j =
      RunIngest(Config("bandai.yaml"),
                work,
                {"ingest.root=" + root, "ingest.max_skipped_fraction=0.9"});
  EXPECT_EQ(j["summary"]["num_skipped"], 2);
  EXPECT_EQ(j["summary"]["captions_generated"], 1);
  const MotionStore s = ReadMotionStore(work + "/ingest/motions.h5");
  ASSERT_EQ(s.motions.size(), 2u);  // walk and its mirror
  EXPECT_EQ(s.content_names[s.motions[0].content],
            "3");  // no cfg/ lists: the index
  EXPECT_EQ(s.motions[0].captions[0].tokens.substr(0, 18),
            "a/DET person/NOUN ");
}

}  // namespace
}  // namespace comand::stages
