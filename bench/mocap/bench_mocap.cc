// Times BVH import of every Bandai clip (read + gunzip, parse, FK, joint
// mapping, 30 → 20 fps resampling) on 1 and 2 threads, and prints Markdown
// table rows. Usage: comand_bench_mocap [BANDAI_DIR] (default
// $COMAND_SHARED/data/bandai, else ../shared/data/bandai beside the source).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "pipeline/core/file_util.h"
#include "pipeline/core/mocap/bvh.h"
#include "pipeline/core/mocap/bvh_import.h"
#include "pipeline/core/parallel.h"

namespace {
namespace fs = std::filesystem;
using comand::mocap::BvhClip;

std::string DefaultRoot() {
  const char* shared = std::getenv("COMAND_SHARED");
  const fs::path base = shared != nullptr
                            ? fs::path(shared)
                            : fs::path(COMAND_SOURCE_DIR) / ".." / "shared";
  return (base / "data" / "bandai").string();
}

std::vector<std::string> FindClips(const std::string& root) {
  std::vector<std::string> clips;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string path = entry.path().string();
    const bool gz =
        path.size() > 7 && path.compare(path.size() - 7, 7, ".bvh.gz") == 0;
    const bool plain =
        path.size() > 4 && path.compare(path.size() - 4, 4, ".bvh") == 0;
    if (entry.is_regular_file() && (gz || plain)) clips.push_back(path);
  }
  std::sort(clips.begin(), clips.end());
  return clips;
}

// Runs body(i) for every clip on `threads` threads; returns the best wall
// time of `repeats` runs in seconds. ParallelFor rethrows the first failure,
// which main() reports: a benchmark on broken input measures nothing.
double Time(int n,
            int threads,
            int repeats,
            const std::function<void(int)>& body) {
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    comand::ParallelFor(n, threads, comand::Schedule::kDynamic, [&](int64_t i) {
      body(static_cast<int>(i));
    });
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    best = std::min(best, seconds);
  }
  return best;
}

// 41000 -> "41,000".
std::string WithThousands(int64_t value) {
  std::string digits = std::to_string(value);
  for (int pos = static_cast<int>(digits.size()) - 3; pos > 0; pos -= 3) {
    digits.insert(pos, ",");
  }
  return digits;
}

void PrintRow(const std::string& what, double seconds, int64_t frames) {
  char time[32];
  std::snprintf(time, sizeof(time), "%.2f s", seconds);
  // Columns of scripts/bench.sh: suite, measurement, ours, reference, ratio.
  // There is no reference loader to run here, so the rate stands in its place.
  std::cout << "| mocap | " << what << " | " << time << " ("
            << WithThousands(static_cast<int64_t>(frames / seconds))
            << " frames/s) | no reference | |" << std::endl;
}

// The benchmark proper; main() reports what it throws.
int Run(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : DefaultRoot();
  const std::vector<std::string> clips = FindClips(root);
  const int n = static_cast<int>(clips.size());
  if (n == 0) {
    std::cerr << root << ": no .bvh or .bvh.gz files\n";
    return EXIT_FAILURE;
  }
  const comand::mocap::BvhImportOptions options;
  constexpr int kRepeats = 3;

  // Untimed pass: warms the page cache and counts the source frames.
  std::vector<std::string> texts(n);
  std::vector<BvhClip> parsed(n);
  int64_t frames = 0;
  for (int i = 0; i < n; ++i) {
    texts[i] = comand::ReadFile(clips[i]);
    parsed[i] = comand::mocap::ParseBvh(texts[i], clips[i]);
    frames += parsed[i].NumFrames();
  }
  const std::string count = std::to_string(n);
  for (int threads : {1, 2}) {
    const double t = Time(n, threads, kRepeats, [&](int i) {
      comand::mocap::LoadBvhAsHumanMl3dJoints(clips[i], options);
    });
    PrintRow("load all " + count + " Bandai clips, " + std::to_string(threads) +
                 (threads == 1 ? " thread" : " threads"),
             t,
             frames);
  }
  // Where the 1-thread time goes.
  PrintRow("of which read + gunzip, 1 thread",
           Time(n, 1, kRepeats, [&](int i) { comand::ReadFile(clips[i]); }),
           frames);
  PrintRow("of which parse (text in memory), 1 thread",
           Time(n,
                1,
                kRepeats,
                [&](int i) { comand::mocap::ParseBvh(texts[i], clips[i]); }),
           frames);
  const comand::mocap::JointMapping mapping =
      comand::mocap::MappingFromOptions(options, "options");
  PrintRow("of which FK + map + resample, 1 thread",
           Time(n,
                1,
                kRepeats,
                [&](int i) {
                  comand::mocap::BvhClipToHumanMl3dJoints(
                      parsed[i], mapping, options, clips[i]);
                }),
           frames);
  return EXIT_SUCCESS;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
  }
  return EXIT_FAILURE;
}
