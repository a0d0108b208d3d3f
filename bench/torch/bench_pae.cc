// Benchmark of one PAE training step (forward, backward, optimiser; batch
// 32, Tw 41, D 67) against the PyTorch reference
// `pae_reference.py pae` (models.md §9), at the paper size (H 22, C 8) and
// the smoke size (H 8, C 4), on 1 and 2 threads.
//
// Usage: comand_bench_pae [SHARED_DIR] [--steps N] [--warmup N] [--runs N]
//                         [--python PATH] [--no-python] [--filter TEXT]
// SHARED_DIR defaults to $COMAND_SHARED, else <source>/../shared. Each
// (size, threads) cell alternates C++ and Python runs `runs` times (default
// 3; --filter keeps the cells whose measurement text contains TEXT, e.g.
// "smoke" or "2 threads"); a run reports the median ms/step over `steps` timed
// steps after `warmup` steps, and a cell reports the median over its runs.
// Prints one Markdown row per cell, `| suite | measurement | ours | reference |
// ratio
// |` (no header: scripts/bench.sh adds it). GLOG_v=1 GLOG_logtostderr=1
// logs each run.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "stages/nn/torch_runtime.h"
#include "stages/pae/torch/pae_model.h"
#include "stages/pae/torch/pae_train.h"

namespace {

using Clock = std::chrono::steady_clock;
using comand::torch_stages::PaeOptions;
using comand::torch_stages::PaeTrainer;
using comand::torch_stages::PeriodicAutoencoder;

struct Args {
  std::string shared;
  std::string python = "/usr/bin/python3";
  std::string filter;  // keep the cells whose measurement contains it
  int steps = 50;      // the reference's default
  int warmup = 5;
  int runs = 3;
  bool with_python = true;
};

struct Case {
  const char* name;  // "paper" | "smoke"
  int64_t hidden, latent;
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
      throw comand::InputError("comand_bench_pae", argv[i], "unknown flag");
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

// Median ms of one PaeTrainer::TrainStep on a fixed random batch, the
// reference's measurement: a fresh model and optimiser per run.
double CppRun(const Case& c, const Args& args) {
  comand::torch_stages::SetTorchThreads(c.threads);
  torch::manual_seed(0);
  PaeOptions options;
  options.hidden_channels = c.hidden;
  options.latent_channels = c.latent;
  options.steps = args.warmup + args.steps;
  PeriodicAutoencoder model(options);
  PaeTrainer trainer(model, options, /*num_windows=*/342248, /*seed=*/0);
  const torch::Tensor x = torch::randn({32, 67, 41});
  for (int i = 0; i < args.warmup; ++i) trainer.TrainStep(x);
  std::vector<double> times;
  for (int i = 0; i < args.steps; ++i) {
    const Clock::time_point start = Clock::now();
    trainer.TrainStep(x);
    times.push_back(
        std::chrono::duration<double, std::milli>(Clock::now() - start)
            .count());
  }
  return Median(times);
}

// Runs the reference and parses "median X" from its report line.
double PythonRun(const Case& c, const Args& args) {
  const std::string command =
      args.python + " " + args.shared + "/bench/pae_reference.py --threads " +
      std::to_string(c.threads) +
      " pae --batch 32 --frames 41 --channels 67 --window 2.0 --hidden " +
      std::to_string(c.hidden) + " --phase-channels " +
      std::to_string(c.latent) + " --steps " + std::to_string(args.steps) +
      " --warmup " + std::to_string(args.warmup) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    throw comand::InputError(command, "", "cannot start the reference");
  }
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

// "train step, paper size (H22 C8 B32), 1 thread"
std::string Measurement(const Case& c) {
  return std::string("train step, ") + c.name + " size (H" +
         std::to_string(c.hidden) + " C" + std::to_string(c.latent) +
         " B32), " + std::to_string(c.threads) +
         (c.threads == 1 ? " thread" : " threads");
}

void PrintRow(const Case& c, double ours, double reference, bool has_ref) {
  char row[256];
  const std::string what = Measurement(c);
  if (has_ref) {
    std::snprintf(row,
                  sizeof(row),
                  "| pae | %s | %.2f ms | %.2f ms (pae_reference.py) | "
                  "%.2fx |",
                  what.c_str(),
                  ours,
                  reference,
                  ours / reference);
  } else {
    std::snprintf(
        row, sizeof(row), "| pae | %s | %.2f ms | - | - |", what.c_str(), ours);
  }
  std::puts(row);
  std::fflush(stdout);
}

int Run(int argc, char** argv) {
  const Args args = ParseArgs(argc, argv);
  const std::vector<Case> cases = {{"paper", 22, 8, 1},
                                   {"paper", 22, 8, 2},
                                   {"smoke", 8, 4, 1},
                                   {"smoke", 8, 4, 2}};
  for (const Case& c : cases) {
    if (Measurement(c).find(args.filter) == std::string::npos) continue;
    std::vector<double> ours, reference;
    for (int r = 0; r < args.runs; ++r) {  // interleaved: C++, Python, ...
      ours.push_back(CppRun(c, args));
      if (args.with_python) reference.push_back(PythonRun(c, args));
      VLOG(1) << Measurement(c) << ", run " << r << ": C++ " << ours.back()
              << " ms, Python " << (args.with_python ? reference.back() : 0.0)
              << " ms";
    }
    PrintRow(c,
             Median(ours),
             args.with_python ? Median(reference) : 0.0,
             args.with_python);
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
  } catch (const std::exception& e) {
    LOG(ERROR) << "internal error: " << e.what();
  }
  return EXIT_FAILURE;
}
