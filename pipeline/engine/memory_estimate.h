#pragma once
// Memory estimates of the stages, checked against the top-level config key
// `memory_limit_mb` before a stage starts (pipeline/engine/runner.h).
//
// Each estimate is the resident memory, in bytes, that a stage adds to the
// process at its peak, from the sizes of its inputs: the big arrays it holds
// at once, not every small buffer. They are deliberately simple upper-bound
// style formulas; timing.json's `peak_rss_mb` records what a stage really
// used. 0 means "unknown": the stage is not refused before it starts, but the
// runner still fails it when its peak RSS exceeds the limit.
//
// The inline formulas below are what each stage's StageSpec::memory
// (stages/<stage>/<stage>_stage.cc) combines; header only, so the stage
// targets need no link to comand_engine. Every stage must declare one
// (pipeline/engine/stage.h); for a torch stage the engine adds
// kTorchRuntimeBytes while libtorch is not mapped yet.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/core/frame_rate.h"
#include "pipeline/core/hdf5_io.h"

namespace comand {

namespace memory {

constexpr int64_t kMiB = int64_t{1} << 20;
constexpr int64_t kFloatBytes = 4;
constexpr int64_t kFeatureDims = 263;  // HumanML3D features per frame
constexpr int64_t kJointValues = 66;   // 22 joints x 3 per frame
constexpr int64_t kPaeInputDims = 67;  // the PAE's normalised input (D)
constexpr int64_t kMaxEvalRows = 196;  // an evaluator input's padded length
// What mapping libtorch adds to a process (the first torch stage pays it;
// pipeline/engine/torch_plugin_api.h: ~160 MB).
constexpr int64_t kTorchRuntimeBytes = 150 * kMiB;

// The motion store in memory (ReadMotionStore): joints and features of
// `frames` frames, f32.
inline int64_t StoreBytes(int64_t frames) {
  return frames * (kFeatureDims + kJointValues) * kFloatBytes;
}

// ingest from files: the loaded items and the assembled store both hold
// every frame (2x the input), a gzip file inflates about 6x first.
inline int64_t IngestFileBytes(int64_t plain_bytes, int64_t gzip_bytes) {
  return 2 * (plain_bytes + 6 * gzip_bytes);
}

// ingest from the synthetic generator: at most `max_frames_total` frames
// (motions x max length, doubled by mirroring), held three times at the
// peak (generated items, the store, the HDF5 write buffer).
inline int64_t IngestSyntheticBytes(int64_t max_frames_total) {
  return 3 * StoreBytes(max_frames_total);
}

// windows: the store it reads (plus the reader's copy); the windows
// themselves are three i32 per window.
inline int64_t WindowsBytes(int64_t frames) {
  return 2 * StoreBytes(frames) + 3 * 4 * frames;
}

// pae / latents: the store (the stage holds it) plus the windows in flight:
// the stages gather [batch, 67, window_length] f32 windows one batch at a
// time (training batches; validation and latent passes of 256), never all
// at once; 8x for the network's activations, gradients and Adam state.
inline int64_t PaeBytes(int64_t frames, int64_t batch, int64_t window_length) {
  return StoreBytes(frames) +
         8 * batch * window_length * kPaeInputDims * kFloatBytes;
}

// clusters: the store, the [n, d] feature matrices (k-means, its distance
// table to k centroids, the ablation's raw windows [n, 67, window_length]
// twice when `raw_windows`) and t-SNE (TsneBytes).
inline int64_t ClustersBytes(int64_t frames,
                             int64_t n,
                             int64_t d,
                             int64_t k,
                             int64_t window_length,
                             bool raw_windows) {
  int64_t bytes = StoreBytes(frames) + 4 * n * d * kFloatBytes + 8 * n * k;
  if (raw_windows) bytes += 2 * n * kPaeInputDims * window_length * kFloatBytes;
  return bytes;
}

// clusters' PCA of `dims`-d rows (stages/clusters/pca.h): the covariance
// [dims, dims] f64 and one working copy of it.
inline int64_t ClustersPcaBytes(int64_t dims) { return 2 * dims * dims * 8; }

// t-SNE of n points (stages/tsne/tsne.h): the exact path (n < exact_below)
// holds all-pairs affinities, about 40 n^2 bytes; the Barnes-Hut path a
// sparse P of 3 * perplexity + 1 neighbours per point (value, index and the
// symmetrised copy: ~48 bytes each) and the kNN distances of one row block.
inline int64_t TsneBytes(int64_t n, double perplexity, int64_t exact_below) {
  if (n < exact_below) return 40 * n * n;
  const int64_t neighbours = static_cast<int64_t>(3 * perplexity) + 1;
  return 48 * n * neighbours + 8 * n * 256;
}

// evaluate: the store, the generation cache after IK and the evaluator's
// weights file (their file sizes, read into memory twice at most), a batch
// of `batch` padded evaluator inputs [batch, 196, 263] f32 with the
// encoders' activations (4x), and the embeddings of `rows` test draws
// (items x crops_per_item) for the real and the generated rows, the texts
// included (4 rows of at most 512 f32 each).
inline int64_t EvaluateBytes(int64_t frames,
                             int64_t file_bytes,
                             int64_t rows,
                             int64_t batch) {
  return StoreBytes(frames) + 2 * file_bytes +
         4 * batch * kMaxEvalRows * kFeatureDims * kFloatBytes +
         4 * rows * 512 * kFloatBytes;
}

// ik: the generated joints of the cache (`cache_bytes`, f32) as f64 for the
// solver (2x), the fitted 263-d features (263/66 = 4x) and the output cache
// being assembled (4x): about 12 times the input file.
inline int64_t IkBytes(int64_t cache_bytes) { return 12 * cache_bytes; }

// A transformer of `parameters` weights trained with Adam(W): weights,
// gradients and both moments (16 bytes per weight), plus the activations a
// backward pass keeps for `batch` sequences of `length` steps through
// `layers` layers of width `width`, feed-forward `ff` and `heads` attention
// maps (about 12 width + 2 ff + 2 heads·length floats per position and
// layer: inputs of the projections, the attention probabilities, dropout
// masks and the feed-forward hidden state).
inline int64_t TransformerTrainingBytes(int64_t parameters,
                                        int64_t batch,
                                        int64_t length,
                                        int64_t layers,
                                        int64_t width,
                                        int64_t ff,
                                        int64_t heads) {
  return 16 * parameters + kFloatBytes * batch * length * layers *
                               (12 * width + 2 * ff + 2 * heads * length);
}

// The weights of a transformer encoder-decoder stack: `layers` layers of
// attention (4 width^2) and feed-forward (2 width ff) weights.
inline int64_t TransformerParameters(int64_t layers,
                                     int64_t width,
                                     int64_t ff) {
  return layers * (4 * width * width + 2 * width * ff);
}

// L2M and T2L: two encoders and a decoder of `num_layers` each (3 stacks),
// trained on `batch` sequences of `length`.
inline int64_t DualTransformerTrainingBytes(int64_t num_layers,
                                            int64_t width,
                                            int64_t ff,
                                            int64_t heads,
                                            int64_t batch,
                                            int64_t length) {
  const int64_t layers = 3 * num_layers;
  return TransformerTrainingBytes(TransformerParameters(layers, width, ff),
                                  batch,
                                  length,
                                  layers,
                                  width,
                                  ff,
                                  heads);
}

// The shape of dataset `name` in the HDF5 file `path`, read from the file's
// metadata only; empty when the file or dataset cannot be read (the stage
// itself reports that problem when it runs).
inline std::vector<int64_t> DatasetShape(const std::string& path,
                                         const std::string& name) {
  try {
    const Hdf5Reader reader(path);
    if (!reader.Has(name)) return {};
    return reader.Shape(name);
  } catch (const InputError&) {
    return {};
  }
}

// The first dimension of that dataset; 0 when unreadable.
inline int64_t DatasetRows(const std::string& path, const std::string& name) {
  const std::vector<int64_t> shape = DatasetShape(path, name);
  return shape.empty() ? 0 : shape[0];
}

// The frame count of a motion store (`ingest/motions.h5`: rows of /features).
inline int64_t StoreFrames(const std::string& motions_h5) {
  return DatasetRows(motions_h5, "/features");
}

// The size of file `path` in bytes; 0 when it cannot be read.
inline int64_t FileBytes(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  return ec ? 0 : static_cast<int64_t>(size);
}

}  // namespace memory

// Defined in comand_engine (pipeline/engine/memory_estimate.cc):

// Resets this process's peak resident set (VmHWM) to its current RSS by
// writing "5" to /proc/self/clear_refs (Linux >= 4.0). false when the
// kernel refuses; VmHWM then stays the peak since the process started.
bool ResetPeakRss();
// VmHWM (peak) and VmRSS (current) of this process from /proc/self/status,
// in bytes; -1 when unavailable.
int64_t PeakRssBytes();
int64_t CurrentRssBytes();

}  // namespace comand
