// comand_bench_eval_torch: evaluator embeddings per second (eval/torch),
// ours (libtorch C++) against the same Python model on the same inputs in
// the same run (tests/eval/torch/evaluator_reference.py bench).
//
// Prints one Markdown row per cell, `| suite | measurement | ours | reference
// | ratio |` (no header: scripts/bench.sh adds it); ratio = ours / reference
// in embeddings per second, so > 1 is faster than the reference.
//
// Usage: comand_bench_eval_torch [--n N] [--repeat R]

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <ATen/Parallel.h>
#include <torch/types.h>

#include "eval/torch/evaluator_model.h"
#include "pipeline/core/error.h"
#include "pipeline/core/npy_io.h"

namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string Shell(const std::string& command, int* status) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) throw comand::InputError(command, "", "cannot start");
  std::string out;
  char buffer[512];
  while (fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
  *status = pclose(pipe);
  return out;
}

void Must(const std::string& command) {
  int status = 0;
  const std::string out = Shell(command, &status);
  if (status != 0) throw comand::InputError(command, "", out);
}

double Field(const std::string& out, const std::string& key) {
  const size_t at = out.find(key + " ");
  if (at == std::string::npos) return -1;
  return std::atof(out.c_str() + at + key.size() + 1);
}

torch::Tensor Load(const std::string& path) {
  comand::NpyArray a = comand::ReadNpy(path);
  torch::Tensor t;
  if (a.dtype == comand::DType::kFloat32) {
    t = torch::from_blob(a.MutableData<float>(), a.shape, torch::kFloat32);
  } else if (a.dtype == comand::DType::kInt64) {
    t = torch::from_blob(a.MutableData<int64_t>(), a.shape, torch::kInt64);
  } else {
    t = torch::from_blob(a.MutableData<int32_t>(), a.shape, torch::kInt32)
            .to(torch::kInt64);
  }
  return t.clone();
}

void Row(const std::string& what, double ours, double ref) {
  if (ref > 0) {
    std::printf(
        "| eval_torch | %s | %.1f /s | %.1f /s (evaluator_reference.py) "
        "| %.2fx |\n",
        what.c_str(),
        ours,
        ref,
        ours / ref);
  } else {
    std::printf("| eval_torch | %s | %.1f /s | - | - |\n", what.c_str(), ours);
  }
  std::fflush(stdout);
}

int Run(int argc, char** argv) {
  int n = 64, repeat = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--n") n = std::atoi(argv[i + 1]);
    if (a == "--repeat") repeat = std::atoi(argv[i + 1]);
  }
  const std::string src = COMAND_SOURCE_DIR;
  const std::string py =
      "/usr/bin/python3 " + src + "/tests/eval/torch/evaluator_reference.py";
  const fs::path dir = fs::temp_directory_path() /
                       ("comand_bench_eval_torch_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string d = dir.string();
  struct Case {
    const char* sizes;
    int dim_word;
  };
  for (const Case c : {Case{"official", 300}, Case{"small", 100}}) {
    const std::string dw = " --dim-word " + std::to_string(c.dim_word);
    Must(py + " checkpoint " + d + "/ck.tar --sizes " + c.sizes + dw);
    Must(py + " inputs " + d + " --n " + std::to_string(n) + dw);
    Must("/usr/bin/python3 " + src + "/tools/convert_evaluator.py " + d +
         "/ck.tar " + d + "/w.h5");
    comand::eval_torch::Evaluator model =
        comand::eval_torch::LoadEvaluatorWeights(d + "/w.h5");
    const torch::Tensor motions = Load(d + "/motions.npy");
    const torch::Tensor m_lens = Load(d + "/m_lens.npy");
    const torch::Tensor words = Load(d + "/words.npy");
    const torch::Tensor pos = Load(d + "/pos.npy");
    const torch::Tensor caps = Load(d + "/cap_lens.npy");
    for (int threads : {1, 2}) {
      at::set_num_threads(threads);
      torch::NoGradGuard no_grad;
      model->EncodeMotion(motions, m_lens);  // warm-up
      auto t0 = Clock::now();
      for (int r = 0; r < repeat; ++r) model->EncodeMotion(motions, m_lens);
      auto t1 = Clock::now();
      for (int r = 0; r < repeat; ++r) model->EncodeText(words, pos, caps);
      auto t2 = Clock::now();
      const double total = static_cast<double>(n) * repeat;
      const double motion_rate =
          total / std::chrono::duration<double>(t1 - t0).count();
      const double text_rate =
          total / std::chrono::duration<double>(t2 - t1).count();
      int status = 0;
      const std::string out = Shell(py + " bench " + d + "/ck.tar " + d +
                                        " --repeat " + std::to_string(repeat) +
                                        " --threads " + std::to_string(threads),
                                    &status);
      const double ref_motion = status == 0 ? Field(out, "motion") : -1;
      const double ref_text = status == 0 ? Field(out, "text") : -1;
      const std::string tail = std::string(", ") + c.sizes + " sizes, batch " +
                               std::to_string(n) + ", " +
                               std::to_string(threads) +
                               (threads == 1 ? " thread" : " threads");
      Row("motion embeddings per second" + tail, motion_rate, ref_motion);
      Row("text embeddings per second" + tail, text_rate, ref_text);
    }
  }
  fs::remove_all(dir);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "comand_bench_eval_torch: %s\n", e.what());
    return 1;
  }
}
