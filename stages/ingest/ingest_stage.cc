#include "stages/ingest/ingest_stage.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include <glog/logging.h>

#include "pipeline/core/frame_rate.h"
#include "pipeline/core/logging.h"
#include "pipeline/core/motion/stats.h"
#include "pipeline/core/parallel.h"
#include "pipeline/engine/memory_estimate.h"
#include "stages/ingest/ingest_source.h"
#include "stages/ingest/splits.h"

namespace comand::stages {
namespace {
namespace fs = std::filesystem;

// Names -> indices in sorted order ("" = -1).
std::vector<std::string> LabelTable(const std::vector<LoadedMotion>& motions,
                                    std::string LoadedMotion::*field) {
  std::set<std::string> names;
  for (const auto& m : motions) {
    if (!(m.*field).empty()) names.insert(m.*field);
  }
  return {names.begin(), names.end()};
}

int32_t IndexOf(const std::vector<std::string>& table,
                const std::string& name) {
  if (name.empty()) return -1;
  return static_cast<int32_t>(
      std::lower_bound(table.begin(), table.end(), name) - table.begin());
}

// The skipped inputs: counts per category and up to 50 messages.
struct SkipTally {
  Json skipped = Json::object(), examples = Json::array();
  int64_t num_skipped = 0;
};

// Tallies the inputs that Load skipped (a non-empty message).
SkipTally TallySkips(const std::vector<std::string>& skip_category,
                     const std::vector<std::string>& skip_message) {
  SkipTally t;
  for (size_t i = 0; i < skip_message.size(); ++i) {
    if (skip_message[i].empty()) continue;
    ++t.num_skipped;
    t.skipped[skip_category[i]] = t.skipped.value(skip_category[i], 0) + 1;
    if (t.examples.size() < 50) t.examples.push_back(skip_message[i]);
  }
  return t;
}

// Draws the splits of the items whose data brought none (every segment and
// mirror of a clip shares its item's split).
void AssignSplits(const std::vector<double>& fractions,
                  uint64_t seed,
                  std::vector<std::optional<LoadedItem>>* items) {
  std::vector<int64_t> need_split;
  std::vector<std::string> split_labels;
  for (int64_t i = 0; i < static_cast<int64_t>(items->size()); ++i) {
    if ((*items)[i] && !(*items)[i]->motions.empty() &&
        !(*items)[i]->motions[0].has_split) {
      need_split.push_back(i);
      split_labels.push_back((*items)[i]->motions[0].content);
    }
  }
  const std::vector<Split> splits =
      StratifiedSplits(split_labels, fractions, seed);
  for (size_t k = 0; k < need_split.size(); ++k) {
    for (LoadedMotion& m : (*items)[need_split[k]]->motions)
      m.record.split = splits[k];
  }
}

// The loaded motions in item order, and what the items reported.
struct LoadedMotions {
  std::vector<LoadedMotion> all;
  std::vector<int64_t> original_of;  // bvh/synthetic mirrors: index in `all`
  int64_t captions_generated = 0, notes = 0, dropped = 0;
};

// Moves the motions out of `items` (logging their notes) and empties it.
LoadedMotions TakeMotions(std::vector<std::optional<LoadedItem>>* items) {
  LoadedMotions out;
  for (std::optional<LoadedItem>& slot : *items) {
    if (!slot) continue;
    LoadedItem& item = *slot;
    out.captions_generated += item.captions_generated;
    out.notes += static_cast<int64_t>(item.notes.size());
    out.dropped += static_cast<int64_t>(item.dropped.size());
    for (const std::string& note : item.notes) LOG(WARNING) << note;
    const int64_t first = static_cast<int64_t>(out.all.size());
    int64_t originals = 0;
    for (const LoadedMotion& m : item.motions)
      originals += m.record.mirrored ? 0 : 1;
    for (size_t k = 0; k < item.motions.size(); ++k) {
      const bool mirrored = item.motions[k].record.mirrored;
      out.original_of.push_back(mirrored && !item.motions[k].has_split
                                    ? first + int64_t(k) - originals
                                    : -1);
      out.all.push_back(std::move(item.motions[k]));
    }
  }
  items->clear();
  return out;
}

// The motion store of `loaded`: label tables, label indices and mirror
// links (the mean and std are left to the caller).
MotionStore BuildStore(const std::string& source_name,
                       const std::string& config,
                       LoadedMotions* loaded) {
  std::vector<LoadedMotion>& all = loaded->all;
  MotionStore store;
  store.source = source_name;
  store.config = config;
  store.content_names = LabelTable(all, &LoadedMotion::content);
  store.style_names = LabelTable(all, &LoadedMotion::style);
  store.verb_names = LabelTable(all, &LoadedMotion::verb);
  std::map<std::string, int32_t> by_name;
  for (size_t i = 0; i < all.size(); ++i)
    by_name.emplace(all[i].record.name, static_cast<int32_t>(i));
  for (size_t i = 0; i < all.size(); ++i) {
    MotionRecord r = std::move(all[i].record);
    r.content = IndexOf(store.content_names, all[i].content);
    r.style = IndexOf(store.style_names, all[i].style);
    r.verb = IndexOf(store.verb_names, all[i].verb);
    if (loaded->original_of[i] >= 0) {
      r.mirror_of = static_cast<int32_t>(loaded->original_of[i]);
    } else if (r.mirrored &&
               r.name.size() > 1) {  // HumanML3D: M012314 -> 012314
      const auto it = by_name.find(r.name.substr(1));
      if (it != by_name.end()) r.mirror_of = it->second;
    }
    store.motions.push_back(std::move(r));
  }
  return store;
}

// Sets the store's feature mean and std: the source's, else the data's.
void SetStoreStats(const IngestSource& source, MotionStore* store) {
  if (source.StatsFromData(&store->mean, &store->std)) return;
  std::vector<RowMatrixXf> clips;
  for (const MotionRecord& r : store->motions) clips.push_back(r.features);
  const motion::MeanStd s = motion::ComputeMeanStd(clips, nullptr, "ingest");
  store->mean = s.mean;
  store->std = s.std;
}

// The stage summary of `store` built from `n` inputs.
Json StoreSummary(const MotionStore& store,
                  int64_t n,
                  const SkipTally& skips,
                  const LoadedMotions& loaded,
                  int64_t* frames) {
  Json per_split = Json::object(), per_label = Json::object();
  *frames = 0;
  for (const MotionRecord& r : store.motions) {
    per_split[SplitName(r.split)] = per_split.value(SplitName(r.split), 0) + 1;
    if (r.content >= 0) {
      const std::string& l = store.content_names[r.content];
      per_label[l] = per_label.value(l, 0) + 1;
    }
    *frames += r.features.rows();
  }
  return {{"inputs", n},
          {"motions", store.motions.size()},
          {"frames", *frames},
          {"splits", per_split},
          {"labels", per_label},
          {"skipped", skips.skipped},
          {"skipped_examples", skips.examples},
          {"captions_generated", loaded.captions_generated},
          {"caption_errors", loaded.notes},
          {"sub_captions_dropped", loaded.dropped}};
}

// One run of the stage under its options.
class IngestRun {
 public:
  IngestRun(IngestOptions options, uint64_t seed)
      : options_(std::move(options)), seed_(seed) {}

  // From the input files' total size (memory::IngestFileBytes), or from the
  // longest clips the generator can make (memory::IngestSyntheticBytes).
  int64_t EstimateMemoryBytes() const {
    if (options_.source == "synthetic") {
      const int64_t frames_per_clip = static_cast<int64_t>(
          options_.synthetic.max_seconds * kFramesPerSecond + 1);
      return memory::IngestSyntheticBytes(options_.synthetic.num_motions *
                                          (options_.mirror ? 2 : 1) *
                                          frames_per_clip);
    }
    int64_t plain = 0, gzip = 0, files = 0;
    std::error_code ec;
    for (fs::recursive_directory_iterator it(options_.root, ec), end;
         !ec && it != end;
         it.increment(ec)) {
      if (!it->is_regular_file(ec)) continue;
      const std::string ext = it->path().extension().string();
      if (ext != ".bvh" && ext != ".gz" && ext != ".npy") continue;
      const int64_t size = static_cast<int64_t>(it->file_size(ec));
      (ext == ".gz" ? gzip : plain) += ec ? 0 : size;
      ++files;
    }
    int64_t bytes = memory::IngestFileBytes(plain, gzip);
    // HumanML3D has a features and a joints file per motion.
    const int64_t items = options_.source == "humanml3d" ? files / 2 : files;
    if (options_.max_motions > 0 && items > options_.max_motions)
      bytes = bytes / items * options_.max_motions;
    return bytes;
  }

  StageReport Run(const RunContext& ctx) {
    std::unique_ptr<IngestSource> source = MakeSource();
    const int64_t n = source->NumItems();
    std::vector<std::optional<LoadedItem>> items(n);
    std::vector<std::string> skip_category(n), skip_message(n);
    Progress progress("ingest", n);
    const int64_t batch = std::max<int64_t>(16, 8 * ctx.num_threads);
    for (int64_t begin = 0; begin < n; begin += batch) {
      const int64_t end = std::min(n, begin + batch);
      ParallelFor(
          end - begin, ctx.num_threads, Schedule::kDynamic, [&](int64_t k) {
            const int64_t i = begin + k;
            try {
              items[i] = source->Load(i);
            } catch (const SkipError& e) {
              skip_category[i] = e.category();
              skip_message[i] = e.what();
            } catch (const InputError& e) {
              skip_category[i] = "bad_input";
              skip_message[i] = e.what();
            }
          });
      for (int64_t i = begin; i < end; ++i) {
        if (!skip_message[i].empty())
          LOG(WARNING) << "skipping " << skip_message[i];
      }
      progress.Update(end);
    }
    return Assemble(
        ctx, *source, &items, skip_category, skip_message, &progress);
  }

 private:
  std::unique_ptr<IngestSource> MakeSource() const {
    if (options_.source == "synthetic")
      return MakeSyntheticSource(options_, seed_);
    if (options_.source == "bvh") return MakeBvhSource(options_);
    return MakeHumanMl3dSource(options_);
  }

  StageReport Assemble(const RunContext& ctx,
                       const IngestSource& source,
                       std::vector<std::optional<LoadedItem>>* items,
                       const std::vector<std::string>& skip_category,
                       const std::vector<std::string>& skip_message,
                       Progress* progress) const {
    const int64_t n = static_cast<int64_t>(items->size());
    const SkipTally skips = TallySkips(skip_category, skip_message);
    const int64_t num_skipped = skips.num_skipped;
    if (n == 0 || num_skipped > options_.max_skipped_fraction * n) {
      throw InputError(
          options_.source == "synthetic" ? "ingest.synthetic" : options_.root,
          "ingest",
          std::to_string(num_skipped) + " of " + std::to_string(n) +
              " inputs skipped, more than ingest.max_skipped_fraction = " +
              std::to_string(options_.max_skipped_fraction));
    }
    AssignSplits(options_.split_fractions, seed_, items);
    LoadedMotions loaded = TakeMotions(items);
    MotionStore store = BuildStore(
        options_.source, ctx.config ? ctx.config->Dump() : "", &loaded);
    SetStoreStats(source, &store);
    WriteMotionStore((ctx.stage_dir / "motions.h5").string(), store);

    StageReport report;
    report.outputs = {"motions.h5"};
    report.num_items = static_cast<int64_t>(store.motions.size());
    report.num_skipped = num_skipped;
    int64_t frames = 0;
    report.summary = StoreSummary(store, n, skips, loaded, &frames);
    progress->Finish(", " + std::to_string(store.motions.size()) +
                     " motions, " + std::to_string(frames) + " frames, " +
                     std::to_string(num_skipped) + " skipped");
    return report;
  }

  IngestOptions options_;
  uint64_t seed_ = 0;
};

IngestOptions OptionsOf(const Config& config) {
  return ReadIngestOptions(config.Section("ingest"));
}

}  // namespace
}  // namespace comand::stages

namespace comand::stage::ingest {
namespace {

Json Params(const Config& c) { return stages::OptionsOf(c).ToJson(); }

int64_t Memory(const RunContext& ctx) {
  return stages::IngestRun(stages::OptionsOf(*ctx.config), ctx.seed)
      .EstimateMemoryBytes();
}

}  // namespace

StageSpec Spec() {
  return {"ingest", {}, Params, Memory, nullptr, stages::IngestOptionDocs};
}

StageReport Run(const RunContext& ctx) {
  return stages::IngestRun(stages::OptionsOf(*ctx.config), ctx.seed).Run(ctx);
}

}  // namespace comand::stage::ingest
