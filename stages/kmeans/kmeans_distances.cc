#include "stages/kmeans/kmeans_distances.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "pipeline/core/parallel.h"

// The kernels are built twice, for AVX2 and for the x86-64 baseline (SSE2),
// and the loader picks one per CPU (GCC function multi-versioning). Both do
// the same IEEE operations lane by lane, so they give the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define COMAND_KMEANS_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define COMAND_KMEANS_CLONES
#endif

namespace comand::clusters {
namespace {

// Eight floats as one GCC vector: one AVX register, or two SSE registers.
typedef float V8 __attribute__((vector_size(32)));
typedef int32_t V8i __attribute__((vector_size(32)));

// Largest tile of centres per pass: 2 x 5 accumulators, two point vectors,
// a broadcast and two differences fill the 16 AVX registers.
constexpr int kMaxTile = 5;

// out[c][p] = squared distance of lane p to centre c, c < NC, summed term
// by term in dimension order as SquaredDistance does.
template <int NC>
inline __attribute__((always_inline)) void Tile(const float* block,
                                                int d,
                                                const float* centres,
                                                float* out) {
  V8 lo[NC], hi[NC];
  for (int c = 0; c < NC; ++c) {
    lo[c] = V8{};
    hi[c] = V8{};
  }
  for (int j = 0; j < d; ++j) {
    V8 x_lo, x_hi;
    std::memcpy(&x_lo, block + j * kLanes, sizeof(V8));
    std::memcpy(&x_hi, block + j * kLanes + 8, sizeof(V8));
#pragma GCC unroll 8
    for (int c = 0; c < NC; ++c) {
      const float s = centres[c * d + j];
      const V8 cv = {s, s, s, s, s, s, s, s};
      const V8 t_lo = x_lo - cv;
      const V8 t_hi = x_hi - cv;
      lo[c] += t_lo * t_lo;
      hi[c] += t_hi * t_hi;
    }
  }
  for (int c = 0; c < NC; ++c) {
    std::memcpy(out + c * kLanes, &lo[c], sizeof(V8));
    std::memcpy(out + c * kLanes + 8, &hi[c], sizeof(V8));
  }
}

// Distances to centres [c0, c0 + n), n <= kMaxTile, into out[n][kLanes].
inline __attribute__((always_inline)) void TileAny(
    const float* block, int d, const float* centres, int n, float* out) {
  switch (n) {
    case 5:
      Tile<5>(block, d, centres, out);
      break;
    case 4:
      Tile<4>(block, d, centres, out);
      break;
    case 3:
      Tile<3>(block, d, centres, out);
      break;
    case 2:
      Tile<2>(block, d, centres, out);
      break;
    default:
      Tile<1>(block, d, centres, out);
      break;
  }
}

}  // namespace

PointBlocks::PointBlocks(const RowMatrixXf& x, int threads)
    : rows_(x.rows()), cols_(static_cast<int>(x.cols())) {
  data_.assign(static_cast<size_t>(num_blocks()) * cols_ * kLanes, 0.f);
  auto copy_block = [&](int64_t b) {
    float* out = data_.data() + b * cols_ * kLanes;
    const int64_t end = std::min<int64_t>(rows_, (b + 1) * kLanes);
    for (int64_t i = b * kLanes; i < end; ++i) {
      const float* row = x.row(i).data();
      for (int j = 0; j < cols_; ++j) out[j * kLanes + i % kLanes] = row[j];
    }
  };
  // One thread copies inline: no OpenMP region, so callers may already run
  // inside one.
  if (EffectiveThreads(threads) == 1) {
    for (int64_t b = 0; b < num_blocks(); ++b) copy_block(b);
  } else {
    ParallelFor(num_blocks(), threads, Schedule::kStatic, copy_block);
  }
}

void GatherBlock(const RowMatrixXf& x,
                 const int64_t* idx,
                 int m,
                 std::vector<float>* block) {
  const int d = static_cast<int>(x.cols());
  block->assign(static_cast<size_t>(d) * kLanes, 0.f);
  float* out = block->data();
  for (int q = 0; q < m; ++q) {
    const float* row = x.row(idx[q]).data();
    for (int j = 0; j < d; ++j) out[j * kLanes + q] = row[j];
  }
}

COMAND_KMEANS_CLONES
void BlockDistances(
    const float* block, int d, const float* centres, int k, float* out) {
  for (int c = 0; c < k; c += kMaxTile) {
    TileAny(
        block, d, centres + c * d, std::min(kMaxTile, k - c), out + c * kLanes);
  }
}

COMAND_KMEANS_CLONES
void BlockNearestTwo(
    const float* block, int d, const float* centres, int k, BlockNearest* out) {
  const float inf = std::numeric_limits<float>::infinity();
  V8 best[2] = {V8{} + inf, V8{} + inf};
  V8 second[2] = {best[0], best[1]};
  V8i label[2] = {V8i{}, V8i{}};
  alignas(32) float dist[kMaxTile * kLanes];
  for (int c0 = 0; c0 < k; c0 += kMaxTile) {
    const int n = std::min(kMaxTile, k - c0);
    TileAny(block, d, centres + c0 * d, n, dist);
    for (int c = 0; c < n; ++c) {
      const V8i index = V8i{} + (c0 + c);
      for (int h = 0; h < 2; ++h) {
        V8 dc;
        std::memcpy(&dc, dist + c * kLanes + 8 * h, sizeof(V8));
        // Lane by lane: if (dc < best) { second = best; best = dc; label = c }
        // else if (dc < second) second = dc; strict, so ties keep the lower
        // index.
        const V8i nearer = dc < best[h];
        const V8 other = dc < second[h] ? dc : second[h];
        second[h] = nearer ? best[h] : other;
        best[h] = nearer ? dc : best[h];
        label[h] = nearer ? index : label[h];
      }
    }
  }
  for (int h = 0; h < 2; ++h) {
    std::memcpy(out->best + 8 * h, &best[h], sizeof(V8));
    std::memcpy(out->second + 8 * h, &second[h], sizeof(V8));
    std::memcpy(out->label + 8 * h, &label[h], sizeof(V8i));
  }
}

COMAND_KMEANS_CLONES
void BlockCandidatePotentials(const float* block,
                              int d,
                              const float* candidates,
                              int num_candidates,
                              const float* closest,
                              float* mins,
                              double* pot) {
  alignas(32) float dist[kMaxTile * kLanes];
  for (int c0 = 0; c0 < num_candidates; c0 += kMaxTile) {
    const int n = std::min(kMaxTile, num_candidates - c0);
    TileAny(block, d, candidates + c0 * d, n, dist);
    for (int c = 0; c < n; ++c) {
      double* p_out = pot + (c0 + c) * kLanes;
      float* m_out = mins + (c0 + c) * kLanes;
      const float* dc = dist + c * kLanes;
      for (int p = 0; p < kLanes; ++p) {
        m_out[p] = std::min(closest[p], dc[p]);
        p_out[p] += static_cast<double>(m_out[p]);
      }
    }
  }
}

COMAND_KMEANS_CLONES
void BlockMinDistance(const float* block,
                      int d,
                      const float* centre,
                      float* closest) {
  alignas(32) float dist[kLanes];
  Tile<1>(block, d, centre, dist);
  for (int p = 0; p < kLanes; ++p) closest[p] = std::min(closest[p], dist[p]);
}

}  // namespace comand::clusters
