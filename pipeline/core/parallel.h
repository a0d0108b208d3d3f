#pragma once
// Exception-safe OpenMP loops (style.md §6, §11).
//
// An exception leaving an OpenMP region calls std::terminate, so ParallelFor
// catches inside the loop, keeps the exception of the lowest failing index
// (deterministic whatever the scheduling) and rethrows it after the loop.
// The body must not depend on which thread runs an item: seed item i with
// `seed + i`, and reduce over fixed chunks in index order.

#include <algorithm>
#include <cstdint>
#include <exception>
#include <limits>
#include <thread>
#include <vector>

namespace comand {

// 0 (or less) means all cores.
inline int EffectiveThreads(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

enum class Schedule { kStatic, kDynamic };

// Calls body(i) for i in [0, n) on `threads` threads.
template <typename Body>
void ParallelFor(int64_t n, int threads, Schedule schedule, const Body& body) {
  std::exception_ptr first_error;
  int64_t first_index = std::numeric_limits<int64_t>::max();
  const int num_threads = EffectiveThreads(threads);
  auto run = [&](int64_t i) {
    try {
      body(i);
    } catch (...) {
#pragma omp critical(comand_parallel_for_error)
      if (i < first_index) {
        first_index = i;
        first_error = std::current_exception();
      }
    }
  };
  if (schedule == Schedule::kStatic) {
#pragma omp parallel for num_threads(num_threads) schedule(static)
    for (int64_t i = 0; i < n; ++i) run(i);
  } else {
#pragma omp parallel for num_threads(num_threads) schedule(dynamic, 1)
    for (int64_t i = 0; i < n; ++i) run(i);
  }
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace comand
