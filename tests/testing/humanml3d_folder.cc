#include "tests/testing/humanml3d_folder.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "pipeline/core/file_util.h"
#include "pipeline/core/motion/features.h"
#include "pipeline/core/npy_io.h"
#include "pipeline/core/synth/synth.h"

namespace comand::testing {
namespace fs = std::filesystem;

void WriteHumanMl3dFolder(const std::string& root,
                          const HumanMl3dFolderOptions& options) {
  for (const char* d : {"new_joint_vecs", "new_joints", "texts"})
    fs::create_directories(root + "/" + d);
  synth::SynthOptions o;
  o.min_seconds = 3.0;
  o.max_seconds = 8.0;
  std::vector<std::string> train, val, test;
  const std::vector<synth::Action> actions = synth::AllActions();
  for (int i = 0; i < options.motions; ++i) {
    const synth::SynthMotion m =
        synth::GenerateOne(actions[i % actions.size()], 100 + i, o);
    const RowMatrixXf f = motion::ExtractFeatures(m.joints);
    char name[16];
    std::snprintf(name, sizeof(name), "%06d", i);
    WriteNpyF32(
        root + "/new_joint_vecs/" + name + ".npy", {f.rows(), 263}, f.data());
    std::ofstream t(root + "/texts/" + name + ".txt");
    t << m.captions[0].text << "#" << m.captions[0].JoinedTokens()
      << "#0.0#0.0\n";
    if (options.special_captions) {
      if (i == 0)
        t << "a person walks.#a/DET person/NOUN walk/VERB#0.0#2.5\n";  // sub-caption,
                                                                       // 50
                                                                       // frames
      if (i == 1)
        t << "too short.#too/ADV short/ADJ#0.0#1.0\n";  // 20 frames: dropped
      if (i == 2) t << "broken line without fields\n";  // malformed: reported
    }
    const int k = i % 6;  // 4 of 6 train, 1 val, 1 test
    (k < 4 ? train : k == 4 ? val : test).push_back(name);
  }
  if (options.broken_inputs) {
    std::vector<float> nan(50 * 263, std::numeric_limits<float>::quiet_NaN());
    WriteNpyF32(root + "/new_joint_vecs/bad_nan.npy", {50, 263}, nan.data());
    std::vector<float> shape(50 * 7, 0.f);
    WriteNpyF32(root + "/new_joint_vecs/bad_shape.npy", {50, 7}, shape.data());
    const std::string good = ReadFile(root + "/new_joint_vecs/000000.npy");
    std::ofstream(root + "/new_joint_vecs/bad_cut.npy", std::ios::binary)
        << good.substr(0, good.size() / 2);
    std::vector<float> shortf(30 * 263, 0.1f);
    WriteNpyF32(
        root + "/new_joint_vecs/bad_short.npy", {30, 263}, shortf.data());
    for (const char* b : {"bad_nan", "bad_shape", "bad_cut", "bad_short"}) {
      std::ofstream(root + "/texts/" + std::string(b) + ".txt")
          << "x.#x/NOUN#0.0#0.0\n";
      test.push_back(b);
    }
  }
  auto write = [&](const char* file, const std::vector<std::string>& names) {
    std::ofstream out(root + "/" + file);
    for (const auto& n : names) out << n << "\n";
  };
  write("train.txt", train);
  write("val.txt", val);
  write("test.txt", test);
  std::vector<float> mean(263, 0.f), std_(263, 1.f);
  WriteNpyF32(root + "/Mean.npy", {263}, mean.data());
  WriteNpyF32(root + "/Std.npy", {263}, std_.data());
}

}  // namespace comand::testing
