// Benchmark of one L2M / T2L training step (dual path: both encoders, the
// decoder twice, AdamW; random data, every position valid) against the
// PyTorch reference `pae_reference.py temos` at the same sizes (models.md
// §9), measured in the same run.
//
// Usage: comand_bench_transformer [SHARED_DIR] [--steps N] [--warmup N]
//            [--runs N] [--python PATH] [--no-python] [--filter TEXT]
// SHARED_DIR defaults to $COMAND_SHARED, else <source>/../shared. Each cell
// alternates C++ and Python runs `runs` times (default 3); a run reports the
// median ms/step over `steps` timed steps after `warmup`, a cell the median
// over its runs. Prints one Markdown row per cell, `| suite | measurement |
// ours | reference | ratio |` (no header). The reference's T2L text encoder
// has a ReLU in front of its Linear (TEMOS's DistilBERT projection); ours
// has none (models.md §4): one elementwise op on [B, L, text_dim].

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <glog/logging.h>
#include <torch/optim/adamw.h>

#include "pipeline/core/eigen_types.h"
#include "pipeline/core/error.h"
#include "pipeline/core/motion/recover.h"
#include "stages/l2m/torch/l2m_model.h"
#include "stages/nn/torch_runtime.h"
#include "stages/t2l/torch/t2l_model.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace ts = comand::torch_stages;

struct Args {
  std::string shared;
  std::string python = "/usr/bin/python3";
  std::string filter;
  int steps = 20;
  int warmup = 3;
  int runs = 3;
  bool with_python = true;
};

struct Case {
  const char* variant;  // "l2m" | "t2l"
  const char* size;     // "smoke" | "small" | "paper"
  int64_t batch, latents, frames, tokens, latent_dim;
  int64_t d, ff, layers;
  int threads;
};

Args ParseArgs(int argc, char** argv) {
  Args args;
  const char* env = std::getenv("COMAND_SHARED");
  args.shared =
      env != nullptr ? env : std::string(COMAND_SOURCE_DIR) + "/../shared";
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--steps") == 0 && has_value) {
      args.steps = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--warmup") == 0 && has_value) {
      args.warmup = std::max(0, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--runs") == 0 && has_value) {
      args.runs = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--python") == 0 && has_value) {
      args.python = argv[++i];
    } else if (std::strcmp(argv[i], "--filter") == 0 && has_value) {
      args.filter = argv[++i];
    } else if (std::strcmp(argv[i], "--no-python") == 0) {
      args.with_python = false;
    } else if (argv[i][0] == '-') {
      throw comand::InputError(
          "comand_bench_transformer", argv[i], "unknown flag");
    } else {
      args.shared = argv[i];
    }
  }
  return args;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <typename StepFn>
double TimeSteps(const Args& args, StepFn step) {
  for (int i = 0; i < args.warmup; ++i) step();
  std::vector<double> times;
  for (int i = 0; i < args.steps; ++i) {
    const Clock::time_point start = Clock::now();
    step();
    times.push_back(
        std::chrono::duration<double, std::milli>(Clock::now() - start)
            .count());
  }
  return Median(times);
}

double CppRun(const Case& c, const Args& args) {
  ts::SetTorchThreads(c.threads);
  torch::manual_seed(0);
  const auto all = [](int64_t b, int64_t n) {
    return torch::ones({b, n}, torch::kBool);
  };
  if (std::string(c.variant) == "l2m") {
    ts::L2mOptions o;
    o.model_dim = c.d;
    o.ff_dim = c.ff;
    o.num_layers = c.layers;
    ts::L2mModel model(o, c.latent_dim);
    model->train();
    torch::optim::AdamW opt(model->parameters(),
                            torch::optim::AdamWOptions(1e-4));
    ts::L2mBatch b;
    b.latents = torch::randn({c.batch, c.latents, c.latent_dim});
    b.latent_valid = all(c.batch, c.latents);
    b.motion = torch::randn({c.batch, c.frames, 67});
    b.motion_valid = all(c.batch, c.frames);
    return TimeSteps(args, [&] {
      opt.zero_grad();
      model->Loss(b).total.backward();
      opt.step();
    });
  }
  ts::T2lOptions o;
  o.model_dim = c.d;
  o.ff_dim = c.ff;
  o.num_layers = c.layers;
  ts::T2lModel model(o, c.latent_dim);
  model->train();
  torch::optim::AdamW opt(model->parameters(),
                          torch::optim::AdamWOptions(1e-4));
  ts::T2lText text;
  text.features = torch::randn({c.batch, c.tokens, 100});
  text.valid = all(c.batch, c.tokens);
  const torch::Tensor latents =
      torch::randn({c.batch, c.latents, c.latent_dim});
  const torch::Tensor valid = all(c.batch, c.latents);
  return TimeSteps(args, [&] {
    opt.zero_grad();
    model->Loss(text, latents, valid).total.backward();
    opt.step();
  });
}

double PythonRun(const Case& c, const Args& args) {
  const std::string command =
      args.python + " " + args.shared + "/bench/pae_reference.py --threads " +
      std::to_string(c.threads) + " temos --variant " + c.variant +
      " --batch " + std::to_string(c.batch) + " --latents " +
      std::to_string(c.latents) + " --frames " + std::to_string(c.frames) +
      " --tokens " + std::to_string(c.tokens) + " --text-dim 100" +
      " --latent-dim " + std::to_string(c.latent_dim) + " --d-model " +
      std::to_string(c.d) + " --layers " + std::to_string(c.layers) + " --ff " +
      std::to_string(c.ff) + " --steps " + std::to_string(args.steps) +
      " --warmup " + std::to_string(args.warmup) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr)
    throw comand::InputError(command, "", "cannot start the reference");
  std::string output;
  char buffer[512];
  while (fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  const size_t at = output.find("median ");
  if (status != 0 || at == std::string::npos) {
    throw comand::InputError(
        command, "", "no 'median' in the reference's output: " + output);
  }
  return std::atof(output.c_str() + at + 7);
}

std::string Measurement(const Case& c) {
  char text[256];
  if (std::string(c.variant) == "l2m") {
    std::snprintf(text,
                  sizeof(text),
                  "train step (dual path), %s size (d%lld L%lld B%lld J%lld "
                  "N%lld), %d thread%s",
                  c.size,
                  static_cast<long long>(c.d),
                  static_cast<long long>(c.layers),
                  static_cast<long long>(c.batch),
                  static_cast<long long>(c.latents),
                  static_cast<long long>(c.frames),
                  c.threads,
                  c.threads == 1 ? "" : "s");
  } else {
    std::snprintf(text,
                  sizeof(text),
                  "train step (dual path), %s size (d%lld L%lld B%lld "
                  "%lld tokens J%lld), %d thread%s",
                  c.size,
                  static_cast<long long>(c.d),
                  static_cast<long long>(c.layers),
                  static_cast<long long>(c.batch),
                  static_cast<long long>(c.tokens),
                  static_cast<long long>(c.latents),
                  c.threads,
                  c.threads == 1 ? "" : "s");
  }
  return text;
}

// Generation of one motion as `comand generate` does it, in eval mode
// without gradients: T2L predicts J latents from the caption's word
// vectors, L2M decodes N frames, the 67-d rows are recovered to joints.
// Random weights at the case's sizes (the time does not depend on them).
double GenerateRun(const Case& c, const Args& args) {
  ts::SetTorchThreads(c.threads);
  torch::manual_seed(0);
  ts::T2lOptions to;
  to.model_dim = c.d;
  to.ff_dim = c.ff;
  to.num_layers = c.layers;
  ts::T2lModel t2l(to, c.latent_dim);
  t2l->eval();
  ts::L2mOptions lo;
  lo.model_dim = c.d;
  lo.ff_dim = c.ff;
  lo.num_layers = c.layers;
  ts::L2mModel l2m(lo, c.latent_dim);
  ts::T2lText text;
  text.features = torch::randn({1, c.tokens, 100});
  text.valid = torch::ones({1, c.tokens}, torch::kBool);
  const torch::Tensor valid = torch::ones({1, c.latents}, torch::kBool);
  return TimeSteps(args, [&] {
    torch::Tensor latents;
    {
      torch::NoGradGuard no_grad;
      latents = t2l->Predict(text, valid)[0];
    }
    const torch::Tensor x =
        ts::DecodeLatents(l2m, latents, c.frames).contiguous();
    comand::RowMatrixXf features = comand::RowMatrixXf::Zero(c.frames, 263);
    for (int64_t t = 0; t < c.frames; ++t)
      for (int64_t d = 0; d < 67; ++d)
        features(t, d) = x[t][d].item<float>() * 0.1f;
    const comand::RowMatrixXf joints =
        comand::motion::RecoverFromRic(features, "bench");
    CHECK_EQ(joints.cols(), 66);
  });
}

int Run(int argc, char** argv) {
  const Args args = ParseArgs(argc, argv);
  // variant, size, B, J, N, tokens, 3C, d, ff, layers, threads
  const std::vector<Case> cases = {
      {"l2m", "smoke", 16, 3, 60, 12, 12, 64, 128, 2, 1},
      {"l2m", "smoke", 16, 3, 60, 12, 12, 64, 128, 2, 2},
      {"l2m", "small", 16, 6, 120, 12, 24, 128, 256, 3, 1},
      {"l2m", "small", 16, 6, 120, 12, 24, 128, 256, 3, 2},
      {"t2l", "smoke", 16, 4, 60, 12, 12, 64, 128, 2, 1},
      {"t2l", "smoke", 16, 4, 60, 12, 12, 64, 128, 2, 2},
      {"t2l", "small", 32, 10, 60, 16, 24, 128, 256, 3, 1},
      {"t2l", "small", 32, 10, 60, 16, 24, 128, 256, 3, 2},
  };
  // Generation per motion: J latents, N = 20·J frames.
  const std::vector<Case> generation = {
      {"generate", "smoke", 1, 4, 80, 12, 12, 64, 128, 2, 1},
      {"generate", "small", 1, 10, 200, 12, 24, 128, 256, 3, 1},
      {"generate", "small", 1, 10, 200, 12, 24, 128, 256, 3, 2},
      {"generate", "paper", 1, 10, 200, 12, 24, 256, 1024, 6, 2},
  };
  for (const Case& c : generation) {
    char what[256];
    std::snprintf(what,
                  sizeof(what),
                  "text -> joints of one %.0f s motion (T2L + L2M decode + "
                  "recover), %s size (d%lld L%lld), %d thread%s",
                  c.frames / 20.0,
                  c.size,
                  static_cast<long long>(c.d),
                  static_cast<long long>(c.layers),
                  c.threads,
                  c.threads == 1 ? "" : "s");
    if (std::string(what).find(args.filter) == std::string::npos) continue;
    std::vector<double> ours;
    for (int r = 0; r < args.runs; ++r) ours.push_back(GenerateRun(c, args));
    const double ms = Median(ours);
    char row[512];
    std::snprintf(row,
                  sizeof(row),
                  "| generate | %s | %.1f ms/motion | %.0f ms (real time) | "
                  "%.0fx faster than real time |",
                  what,
                  ms,
                  c.frames * 50.0,
                  c.frames * 50.0 / ms);
    std::puts(row);
    std::fflush(stdout);
  }
  for (const Case& c : cases) {
    const std::string what = Measurement(c);
    if (what.find(args.filter) == std::string::npos) continue;
    std::vector<double> ours, reference;
    for (int r = 0; r < args.runs; ++r) {
      ours.push_back(CppRun(c, args));
      if (args.with_python) reference.push_back(PythonRun(c, args));
    }
    const double o = Median(ours);
    char row[512];
    if (args.with_python) {
      const double ref = Median(reference);
      std::snprintf(row,
                    sizeof(row),
                    "| %s | %s | %.2f ms | %.2f ms (pae_reference.py) | "
                    "%.2fx |",
                    c.variant,
                    what.c_str(),
                    o,
                    ref,
                    o / ref);
    } else {
      std::snprintf(row,
                    sizeof(row),
                    "| %s | %s | %.2f ms | - | - |",
                    c.variant,
                    what.c_str(),
                    o);
    }
    std::puts(row);
    std::fflush(stdout);
  }
  return EXIT_SUCCESS;
}

}  // namespace

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  try {
    return Run(argc, argv);
  } catch (const comand::InputError& e) {
    LOG(ERROR) << e.what();
  } catch (const c10::Error& e) {
    LOG(ERROR) << "libtorch: " << e.what_without_backtrace();
  }
  return EXIT_FAILURE;
}
