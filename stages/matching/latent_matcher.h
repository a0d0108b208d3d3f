#pragma once
// Matching of predicted latents against the training latent database
// (models.md §5): each query vector is replaced by a database vector, its
// nearest (plain matching) or one of its k nearest drawn uniformly
// (stochastic matching). Distances are squared L2 in the normalised space.
//
// Search is FLANN randomized kd-trees (MatchOptions::trees, ::checks) or, with
// MatchOptions::exact, brute force (exact_knn.h). Either way the k candidates
// of a query are ordered by SquaredDistanceF64, ties by lowest index; FLANN
// may miss true neighbours (recall@1 >= 0.99 at the defaults), exact never.
//
// Seeding. FLANN draws its split dimensions from the C library's rand(),
// which flann::seed_random() seeds, and FLANN 1.9.2 also shuffles the rows
// with std::random_device before each tree, which nothing seeds. Our
// translation unit routes that device to rand() too, so the trees are a
// function of (database, trees, seed) alone: two builds with the same seed
// give the same index and the same results (std::rand is process-global, so
// builds are serialised by a lock). Code elsewhere in the binary that needs
// FLANN kd-trees over floats should go through this class: another
// instantiation of flann::KDTreeIndex<flann::L2<float>> without that routing
// would be a second definition of the same template (ODR).
//
// Save/load. FLANN's own serialisation writes the uninitialised split value
// of every leaf, so its bytes differ between identical builds; a stage file
// must not. Save() therefore writes the database and the build parameters
// (file layout below), and Load() rebuilds the same trees from the seed,
// checking them against a fingerprint stored at save time: the FLANN nearest
// neighbours of 64 fixed probe queries at 8 checks, which depend on the exact
// tree structure. A mismatch (another FLANN or C library) is an InputError.
//
// File layout (HDF5):
//   /database     [N, D] f32  the normalised latents, row i = vector i
//   /flann_probe  [64] i64    fingerprint (absent in exact mode)
//   attributes on "/": format = "comand.latent_matcher.v1", trees, checks,
//   exact (0|1), k, seed (decimal strings)

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/core/eigen_types.h"
#include "stages/matching/exact_knn.h"
#include "stages/matching/match_options.h"

namespace comand::matching {

class LatentMatcher {
 public:
  // Takes the database [N, D] f32 (N >= 1, finite; throws InputError naming
  // `source` otherwise) and builds the FLANN index unless options.exact.
  // `seed` seeds the trees (folded to 32 bits for flann::seed_random).
  LatentMatcher(RowMatrixXf database,
                const MatchOptions& options,
                uint64_t seed,
                const std::string& source = "latent database");
  ~LatentMatcher();
  LatentMatcher(LatentMatcher&&) noexcept;
  LatentMatcher& operator=(LatentMatcher&&) noexcept;

  // Writes the file described above through a temporary file.
  void Save(const std::string& path) const;
  // Reads a file written by Save() and rebuilds its index. Throws InputError
  // naming the file on a bad file or a fingerprint mismatch.
  static LatentMatcher Load(const std::string& path);

  int64_t size() const;  // N
  int dim() const;       // D
  const MatchOptions& options() const;
  uint64_t seed() const;
  const RowMatrixXf& database() const;  // [N, D], owned

  // The k nearest database rows of each query ([J, D] f32, finite; throws
  // InputError otherwise), nearest first, by FLANN or exact search. Throws
  // InputError unless 1 <= k <= N. `threads` 0: all cores; results do not
  // depend on it.
  Neighbours KNearest(const RowMatrixXf& queries, int k, int threads) const;
  // [J] index of the nearest database row of each query (KNearest, k = 1).
  std::vector<int64_t> Nearest(const RowMatrixXf& queries, int threads) const;
  // [J] stochastic matching: for query j, one of its options().k nearest,
  // rank UniformDraw(seed, draw_keys[j], k). draw_keys [J] identify the
  // draws (the caller's position of each latent in its generation cache), so
  // a draw never depends on a thread or on the other queries. k = 1 is
  // Nearest().
  std::vector<int64_t> StochasticMatch(const RowMatrixXf& queries,
                                       const std::vector<uint64_t>& draw_keys,
                                       uint64_t seed,
                                       int threads) const;
  // [J, D] the stored rows at `indices`.
  RowMatrixXf Gather(const std::vector<int64_t>& indices) const;

 private:
  struct Impl;
  explicit LatentMatcher(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A uniform integer in [0, n) (n >= 1), a pure function of (seed, key):
// SplitMix64 seeded with a mix of both, with rejection, so exactly uniform.
int UniformDraw(uint64_t seed, uint64_t key, int n);

}  // namespace comand::matching
