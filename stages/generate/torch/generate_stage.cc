#include "stages/generate/generate_stage.h"

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include <glog/logging.h>
#include <torch/types.h>

#include "pipeline/core/error.h"
#include "pipeline/core/logging.h"
#include "pipeline/engine/stage.h"
#include "stages/evaluate/test_items.h"
#include "stages/generate/generate_options.h"
#include "stages/generate/generation_cache.h"
#include "stages/generate/torch/generate_stage.h"
#include "stages/generate/torch/synthesis.h"
#include "stages/ingest/motion_store.h"
#include "stages/l2m/torch/l2m_model.h"
#include "stages/l2m/torch/l2m_stage.h"
#include "stages/matching/latent_matcher.h"
#include "stages/nn/torch_runtime.h"
#include "stages/t2l/t2l_options.h"
#include "stages/t2l/torch/t2l_model.h"
#include "stages/windows/windows.h"

namespace comand::torch_stages {
namespace {

using generate::CacheKey;
using generate::CacheVariant;

RowMatrixXf ToMatrix(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kCPU).to(torch::kFloat32).contiguous();
  RowMatrixXf m(c.size(0), c.size(1));
  std::copy_n(c.data_ptr<float>(), m.size(), m.data());
  return m;
}

// Everything one key needs, shared by the variants.
struct Generator {
  L2mModel l2m;
  T2lModel t2l;
  const T2lTextBackend* backend;
  const stages::MotionStore* store;
  torch::Device device;

  // Normalised latents [J, 3C] of a caption for L'+1 frames.
  RowMatrixXf Latents(const stages::StoredCaption& caption, int length) {
    const int64_t j = stages::NumLatents(length + 1);
    return ToMatrix(PredictLatents(t2l, *backend, backend->Words(caption), j));
  }

  // Joints [L'+1, 66] of normalised latents.
  RowMatrixXf Joints(const RowMatrixXf& latents,
                     int length,
                     const std::string& source) {
    return LatentsToJoints(l2m, latents, length + 1, *store, device, source);
  }
};

// The training-split latents: the matching database.
RowMatrixXf TrainLatents(const stages::MotionStore& store,
                         const LatentTable& table) {
  std::vector<int64_t> rows;
  for (int m : store.IndicesOf(stages::Split::kTrain)) {
    for (int64_t r = table.motion_offset[m]; r < table.motion_offset[m + 1];
         ++r)
      rows.push_back(r);
  }
  RowMatrixXf db(rows.size(), table.dim());
  for (size_t i = 0; i < rows.size(); ++i) db.row(i) = table.norm.row(rows[i]);
  return db;
}

// The keys: every caption of every test item at both crop lengths;
// identical captions share entries.
std::map<CacheKey, const stages::StoredCaption*> CacheKeys(
    const stages::MotionStore& store,
    const std::vector<evaluate::TestItem>& items) {
  std::map<CacheKey, const stages::StoredCaption*> keys;
  for (const evaluate::TestItem& it : items) {
    for (int c : it.captions) {
      const stages::StoredCaption& cap = store.motions[it.motion].captions[c];
      for (int length : evaluate::CropLengths(it.num_rows))
        keys.emplace(CacheKey{cap.text, length, -1}, &cap);
    }
  }
  return keys;
}

// The plain and matched variants: the joints of each key's predicted
// latents, and of their nearest training latents.
void GenerateKeys(const std::map<CacheKey, const stages::StoredCaption*>& keys,
                  const matching::LatentMatcher& matcher,
                  int threads,
                  Generator* gen,
                  generate::GenerationCache* cache) {
  CacheVariant& plain = cache->variants[generate::kVariantPlain];
  CacheVariant& matched = cache->variants[generate::kVariantMatched];
  Progress progress("generate", static_cast<int64_t>(keys.size()));
  for (const auto& [key, caption] : keys) {
    const std::string source = "generate: \"" + key.caption + "\"";
    const RowMatrixXf latents = gen->Latents(*caption, key.length);
    plain.Add(key, gen->Joints(latents, key.length, source));
    const RowMatrixXf nearest =
        matcher.Gather(matcher.Nearest(latents, threads));
    matched.Add(key, gen->Joints(nearest, key.length, source));
    progress.Advance();
  }
  progress.Finish();
}

// The multimodality variant, drawn once with the seed (evaluation.md
// §11.1): repeated stochastic matches of sampled test captions. Returns the
// number of items drawn.
int64_t GenerateMultimodal(const generate::GenerateOptions& options,
                           const std::vector<evaluate::TestItem>& items,
                           const stages::MotionStore& store,
                           const matching::LatentMatcher& matcher,
                           uint64_t seed,
                           int threads,
                           Generator* gen,
                           generate::GenerationCache* cache) {
  CacheVariant& mm = cache->variants[generate::kVariantMultimodal];
  std::mt19937_64 rng(seed ^ 0x6d6d5f73657473ull);  // "mm_sets"
  std::vector<int> order(items.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  for (size_t i = order.size(); i > 1; --i)
    std::swap(order[i - 1], order[rng() % i]);
  const int64_t mm_items =
      std::min<int64_t>(options.mm_num_samples, order.size());
  Progress mm_progress("generate multimodality",
                       mm_items * options.mm_num_repeats);
  for (int64_t s = 0; s < mm_items; ++s) {
    const evaluate::TestItem& it = items[order[s]];
    const int c = it.captions[rng() % it.captions.size()];
    const stages::StoredCaption& cap = store.motions[it.motion].captions[c];
    const int length = evaluate::CropLengths(it.num_rows)[0];
    const RowMatrixXf latents = gen->Latents(cap, length);
    for (int64_t r = 0; r < options.mm_num_repeats; ++r) {
      const CacheKey key{cap.text, length, static_cast<int>(r)};
      if (mm.Find(key) >= 0) continue;  // a caption drawn twice
      std::vector<uint64_t> draw_keys(latents.rows());
      for (int64_t j = 0; j < latents.rows(); ++j)
        draw_keys[j] =
            ((static_cast<uint64_t>(s) * options.mm_num_repeats + r) << 16) + j;
      const RowMatrixXf drawn = matcher.Gather(
          matcher.StochasticMatch(latents, draw_keys, seed, threads));
      mm.Add(key, gen->Joints(drawn, length, "generate: \"" + cap.text + "\""));
      mm_progress.Advance();
    }
  }
  mm_progress.Finish();
  return mm_items;
}

}  // namespace

StageReport RunGenerateStage(const RunContext& ctx) {
  const generate::GenerateOptions options =
      generate::ReadGenerateOptions(ctx.config->Section("generate"));
  const stages::T2lOptions t2l_options =
      stages::ReadT2lOptions(ctx.config->Section("t2l"));
  const torch::Device device = ParseDevice(ctx.config_path, ctx.device);
  const std::string store_path =
      (ctx.InputDir("ingest") / "motions.h5").string();
  const stages::MotionStore store = stages::ReadMotionStore(store_path);
  const LatentTable table =
      ReadLatentTable((ctx.InputDir("latents") / "latents.h5").string());

  Generator gen{LoadL2mModel(ctx.InputDir("l2m").string()),
                LoadT2lModel(ctx.InputDir("t2l").string()),
                nullptr,
                &store,
                device};
  const T2lTextBackend backend(t2l_options);
  gen.backend = &backend;
  gen.l2m->to(device);
  gen.t2l->to(device);

  const matching::LatentMatcher matcher(
      TrainLatents(store, table), options.match, ctx.seed, store_path);
  matcher.Save((ctx.stage_dir / "matcher.h5").string());

  const std::vector<evaluate::TestItem> items =
      evaluate::BuildTestItems(store, stages::Split::kTest);
  if (items.empty())
    throw InputError(store_path, "test split", "no test items to generate for");
  const std::map<CacheKey, const stages::StoredCaption*> keys =
      CacheKeys(store, items);

  generate::GenerationCache cache;
  cache.width = 66;
  const int threads = ctx.num_threads;
  GenerateKeys(keys, matcher, threads, &gen, &cache);
  const int64_t mm_items =
      options.multimodality
          ? GenerateMultimodal(
                options, items, store, matcher, ctx.seed, threads, &gen, &cache)
          : 0;

  generate::WriteGenerationCache((ctx.stage_dir / "cache.h5").string(), cache);
  StageReport report;
  report.num_items = static_cast<int64_t>(keys.size());
  report.outputs = {"cache.h5", "matcher.h5", "report.json"};
  report.summary = {
      {"keys", keys.size()},
      {"test_items", items.size()},
      {"database", matcher.size()},
      {"mm_items", mm_items},
      {"mm_repeats", options.multimodality ? options.mm_num_repeats : 0}};
  WriteJson((ctx.stage_dir / "report.json").string(), report.summary);
  return report;
}

}  // namespace comand::torch_stages

COMAND_STAGE_RUN(generate, ::comand::torch_stages::RunGenerateStage)
