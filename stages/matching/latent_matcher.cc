#include "stages/matching/latent_matcher.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <random>  // the real std::random_device, before the macro below
#include <utility>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/core/parallel.h"

namespace comand::matching::internal {
// FLANN 1.9.2 writes `std::random_device rd; std::mt19937 g(rd());` before
// each tree (kdtree_index.h), which no seed reaches. The macro below turns
// that statement into `std::mt19937 unused; FlannRandomDevice rd;`, a device
// that draws from std::rand(), the stream flann::seed_random() seeds. It is
// active only while the FLANN headers are read, in this file only.
struct FlannRandomDevice {
  unsigned int operator()() { return static_cast<unsigned int>(std::rand()); }
};
}  // namespace comand::matching::internal

#define random_device              \
  mt19937 comand_flann_unused_rng; \
  ::comand::matching::internal::FlannRandomDevice
#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_index.h>
#include <flann/util/result_set.h>
#undef random_device

namespace comand::matching {
namespace {

using FlannIndex = flann::KDTreeIndex<flann::L2<float>>;

constexpr const char* kFormat = "comand.latent_matcher.v1";
constexpr int kNumProbes = 64;
constexpr int kProbeChecks = 8;
constexpr int64_t kFlannBlock = 16;  // queries per task

// std::rand() is one process-wide stream: one FLANN build at a time.
std::mutex& FlannBuildMutex() {
  static std::mutex mutex;
  return mutex;
}

uint64_t SplitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

void CheckFinite(const RowMatrixXf& m,
                 const std::string& source,
                 const std::string& what) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    if (!m.row(i).allFinite()) {
      throw InputError(source,
                       what + " row " + std::to_string(i),
                       "expected finite values, got NaN or inf");
    }
  }
}

}  // namespace

int UniformDraw(uint64_t seed, uint64_t key, int n) {
  CHECK_GE(n, 1);
  uint64_t mix = seed;
  uint64_t state = SplitMix64(&mix) ^ (key * 0xd1342543de82ef95ULL);
  const uint64_t range = static_cast<uint64_t>(n);
  // Reject the top partial copy of [0, n) so every value is equally likely.
  const uint64_t limit = std::numeric_limits<uint64_t>::max() -
                         std::numeric_limits<uint64_t>::max() % range;
  for (;;) {
    const uint64_t x = SplitMix64(&state);
    if (x < limit) return static_cast<int>(x % range);
  }
}

struct LatentMatcher::Impl {
  RowMatrixXf database;  // borrowed by both indexes: never reallocated
  MatchOptions options;
  uint64_t seed = 0;
  std::unique_ptr<ExactIndex> exact;
  std::unique_ptr<FlannIndex> flann;

  void Build() {
    exact = std::make_unique<ExactIndex>(database);
    if (options.exact) return;
    flann::Matrix<float> data(
        database.data(), database.rows(), database.cols());
    std::lock_guard<std::mutex> lock(FlannBuildMutex());
    flann::seed_random(static_cast<unsigned int>(seed ^ (seed >> 32)));
    flann = std::make_unique<FlannIndex>(
        data, flann::KDTreeIndexParams(options.trees));
    flann->buildIndex();
  }

  // FLANN's k candidates of query q, re-ranked by SquaredDistanceF64.
  void FlannQuery(const float* q,
                  int k,
                  int checks,
                  int64_t* indices,
                  double* distances) const {
    std::vector<size_t> found(k);
    std::vector<float> found_dist(k);
    flann::SearchParams params(checks);
    if (k > KNN_HEAP_THRESHOLD) {
      flann::KNNResultSet2<float> result(k);
      flann->findNeighbors(result, q, params);
      CHECK_EQ(result.size(), static_cast<size_t>(k));
      result.copy(found.data(), found_dist.data(), k, true);
    } else {
      flann::KNNSimpleResultSet<float> result(k);
      flann->findNeighbors(result, q, params);
      CHECK_EQ(result.size(), static_cast<size_t>(k));
      result.copy(found.data(), found_dist.data(), k, true);
    }
    const int d = static_cast<int>(database.cols());
    for (int r = 0; r < k; ++r) {
      indices[r] = static_cast<int64_t>(found[r]);
      distances[r] = SquaredDistanceF64(q, database.row(indices[r]).data(), d);
    }
    SortByDistanceThenIndex(distances, indices, k);
  }

  // The fingerprint of the trees: nearest neighbours of midpoints of fixed
  // row pairs at a tiny check budget, which depends on every split.
  std::vector<int64_t> Probe() const {
    const int64_t n = database.rows();
    std::vector<int64_t> out(kNumProbes);
    for (int p = 0; p < kNumProbes; ++p) {
      const int64_t a = p * n / kNumProbes;
      const int64_t b = (a + n / 2 + 1) % n;
      const Eigen::RowVectorXf q =
          (0.5f * (database.row(a) + database.row(b))).eval();
      double dist = 0.0;
      FlannQuery(q.data(), 1, kProbeChecks, &out[p], &dist);
    }
    return out;
  }
};

LatentMatcher::LatentMatcher(std::unique_ptr<Impl> impl)
    : impl_(std::move(impl)) {}

LatentMatcher::LatentMatcher(RowMatrixXf database,
                             const MatchOptions& options,
                             uint64_t seed,
                             const std::string& source)
    : impl_(std::make_unique<Impl>()) {
  options.Check(ConfigNode::Detached(source));
  if (database.rows() < 1 || database.cols() < 1) {
    throw InputError(source,
                     "database",
                     "expected shape [N >= 1, D >= 1], got [" +
                         std::to_string(database.rows()) + ", " +
                         std::to_string(database.cols()) + "]");
  }
  CheckFinite(database, source, "database");
  impl_->database = std::move(database);
  impl_->options = options;
  impl_->seed = seed;
  impl_->Build();
}

LatentMatcher::~LatentMatcher() = default;
LatentMatcher::LatentMatcher(LatentMatcher&&) noexcept = default;
LatentMatcher& LatentMatcher::operator=(LatentMatcher&&) noexcept = default;

int64_t LatentMatcher::size() const { return impl_->database.rows(); }
int LatentMatcher::dim() const {
  return static_cast<int>(impl_->database.cols());
}
const MatchOptions& LatentMatcher::options() const { return impl_->options; }
uint64_t LatentMatcher::seed() const { return impl_->seed; }
const RowMatrixXf& LatentMatcher::database() const { return impl_->database; }

void LatentMatcher::Save(const std::string& path) const {
  Hdf5Writer w(path);
  w.WriteMatrix("/database", impl_->database);
  if (impl_->flann) {
    const std::vector<int64_t> probe = impl_->Probe();
    w.WriteVector("/flann_probe", probe);
  }
  const MatchOptions& o = impl_->options;
  w.SetAttribute("/", "format", kFormat);
  w.SetAttribute("/", "trees", std::to_string(o.trees));
  w.SetAttribute("/", "checks", std::to_string(o.checks));
  w.SetAttribute("/", "exact", o.exact ? "1" : "0");
  w.SetAttribute("/", "k", std::to_string(o.k));
  w.SetAttribute("/", "seed", std::to_string(impl_->seed));
  w.Commit();
}

namespace {

// A decimal attribute, or InputError naming the file and attribute.
uint64_t ReadNumber(const Hdf5Reader& r, const std::string& key) {
  const std::string text = r.ReadAttribute("/", key);
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || text[0] == '-') {
    throw InputError(
        r.path(), "/@" + key, "expected a decimal number, got '" + text + "'");
  }
  return v;
}

int ReadInt(const Hdf5Reader& r, const std::string& key) {
  const uint64_t v = ReadNumber(r, key);
  if (v > static_cast<uint64_t>(std::numeric_limits<int>::max())) {
    throw InputError(
        r.path(), "/@" + key, "out of range: " + std::to_string(v));
  }
  return static_cast<int>(v);
}

}  // namespace

LatentMatcher LatentMatcher::Load(const std::string& path) {
  Hdf5Reader r(path);
  const std::string format = r.ReadAttribute("/", "format");
  if (format != kFormat) {
    throw InputError(
        path,
        "/@format",
        "expected '" + std::string(kFormat) + "', got '" + format + "'");
  }
  MatchOptions options;
  options.trees = ReadInt(r, "trees");
  options.checks = ReadInt(r, "checks");
  options.exact = ReadInt(r, "exact") != 0;
  options.k = ReadInt(r, "k");
  const uint64_t seed = ReadNumber(r, "seed");
  LatentMatcher matcher(r.ReadMatrixF32("/database", -1), options, seed, path);
  if (!options.exact) {
    const std::vector<int64_t> saved = r.ReadI64("/flann_probe", {kNumProbes});
    if (saved != matcher.impl_->Probe()) {
      throw InputError(path,
                       "/flann_probe",
                       "the rebuilt FLANN index differs from the saved one "
                       "(another FLANN or C library?)");
    }
  }
  return matcher;
}

Neighbours LatentMatcher::KNearest(const RowMatrixXf& queries,
                                   int k,
                                   int threads) const {
  const std::string source = "matching";
  if (queries.cols() != dim()) {
    throw InputError(source,
                     "queries",
                     "expected shape [J, " + std::to_string(dim()) +
                         "], got [" + std::to_string(queries.rows()) + ", " +
                         std::to_string(queries.cols()) + "]");
  }
  if (k < 1 || k > size()) {
    throw InputError(source,
                     "match_k",
                     "must be in [1, " + std::to_string(size()) +
                         "] (the database size), got " + std::to_string(k));
  }
  CheckFinite(queries, source, "queries");
  if (impl_->options.exact) return impl_->exact->Search(queries, k, threads);
  const int64_t num_queries = queries.rows();
  Neighbours out;
  out.k = k;
  out.indices.resize(num_queries * k);
  out.distances.resize(num_queries * k);
  const int64_t num_blocks = (num_queries + kFlannBlock - 1) / kFlannBlock;
  ParallelFor(num_blocks, threads, Schedule::kStatic, [&](int64_t b) {
    const int64_t end = std::min(num_queries, (b + 1) * kFlannBlock);
    for (int64_t j = b * kFlannBlock; j < end; ++j) {
      impl_->FlannQuery(queries.row(j).data(),
                        k,
                        impl_->options.checks,
                        &out.indices[j * k],
                        &out.distances[j * k]);
    }
  });
  return out;
}

std::vector<int64_t> LatentMatcher::Nearest(const RowMatrixXf& queries,
                                            int threads) const {
  return KNearest(queries, 1, threads).indices;
}

std::vector<int64_t> LatentMatcher::StochasticMatch(
    const RowMatrixXf& queries,
    const std::vector<uint64_t>& draw_keys,
    uint64_t seed,
    int threads) const {
  if (static_cast<int64_t>(draw_keys.size()) != queries.rows()) {
    throw InputError("matching",
                     "draw_keys",
                     "expected one key per query (" +
                         std::to_string(queries.rows()) + "), got " +
                         std::to_string(draw_keys.size()));
  }
  const int k = impl_->options.k;
  const Neighbours nn = KNearest(queries, k, threads);
  std::vector<int64_t> out(queries.rows());
  for (int64_t j = 0; j < queries.rows(); ++j) {
    out[j] = nn.index(j, k == 1 ? 0 : UniformDraw(seed, draw_keys[j], k));
  }
  return out;
}

RowMatrixXf LatentMatcher::Gather(const std::vector<int64_t>& indices) const {
  RowMatrixXf out(static_cast<Eigen::Index>(indices.size()), dim());
  for (size_t j = 0; j < indices.size(); ++j) {
    CHECK(indices[j] >= 0 && indices[j] < size()) << indices[j];
    out.row(j) = impl_->database.row(indices[j]);
  }
  return out;
}

}  // namespace comand::matching
