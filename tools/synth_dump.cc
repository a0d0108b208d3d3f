// comand_synth_dump: writes one synthetic clip per action for a look with
// tools/render_motion.py.
//
//   comand_synth_dump OUT_DIR [--seed N] [--no-placement] [--per-action K]
//
// For clip k of each action: OUT_DIR/<action>[_k].npy, joint positions
// [T, 22, 3] float32 (m, Y up), and one line per clip in OUT_DIR/index.tsv
// (file, frames, seed, the first caption).

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/core/npy_io.h"
#include "pipeline/core/synth/synth.h"

namespace {

int Run(int argc, char** argv) {
  using namespace comand;
  if (argc < 2) {
    std::cerr << "usage: " << argv[0]
              << " OUT_DIR [--seed N] [--no-placement] [--per-action K]\n";
    return EXIT_FAILURE;
  }
  const std::filesystem::path out = argv[1];
  uint64_t seed = 1;
  int per_action = 1;
  synth::SynthOptions options;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--seed" && i + 1 < argc) {
      seed = std::stoull(argv[++i]);
    } else if (arg == "--per-action" && i + 1 < argc) {
      per_action = std::stoi(argv[++i]);
    } else if (arg == "--no-placement") {
      options.random_placement = false;
    } else {
      throw InputError("command line", arg, "unknown argument");
    }
  }
  std::filesystem::create_directories(out);
  std::ofstream index(out / "index.tsv");
  index << "file\tframes\tseed\tcaption\n";
  for (synth::Action action : synth::AllActions()) {
    for (int k = 0; k < per_action; ++k) {
      const uint64_t clip_seed =
          seed + 1000 * k + static_cast<uint64_t>(action);
      const synth::SynthMotion m =
          synth::GenerateOne(action, clip_seed, options);
      const std::string name = m.action_name +
                               (per_action > 1 ? "_" + std::to_string(k) : "") +
                               ".npy";
      std::vector<float> data(m.joints.size());
      for (Eigen::Index i = 0; i < m.joints.size(); ++i) {
        data[i] = static_cast<float>(m.joints.data()[i]);
      }
      WriteNpyF32((out / name).string(), {m.joints.rows(), 22, 3}, data.data());
      index << name << "\t" << m.num_frames() << "\t" << clip_seed << "\t"
            << m.captions[0].text << "\n";
    }
  }
  return EXIT_SUCCESS;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const comand::InputError& e) {
    std::cerr << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
  }
  return EXIT_FAILURE;
}
