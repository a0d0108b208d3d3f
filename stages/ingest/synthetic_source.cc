// The built-in synthetic source: procedural clips with action labels and
// template captions (pipeline/core/synth/synth.h).

#include <algorithm>

#include "pipeline/core/frame_rate.h"
#include "pipeline/core/synth/synth.h"
#include "stages/ingest/ingest_source.h"

namespace comand::stages {
namespace {

class SyntheticSource : public IngestSource {
 public:
  SyntheticSource(const IngestOptions& options, uint64_t seed)
      : options_(options) {
    synth_ = options.synthetic;
    synth_.seed = seed;
    // A clip of T frames has T - 1 feature rows: keep every clip above
    // ingest.min_frames instead of generating clips that would be skipped.
    synth_.min_seconds =
        std::max(synth_.min_seconds, (options.min_frames + 1) / kFps);
    synth_.max_seconds = std::max(synth_.max_seconds, synth_.min_seconds);
    synth_.Check("ingest.synthetic");
    for (const std::string& name : synth_.actions) {
      synth::Action a;
      synth::ParseAction(name, &a);
      actions_.push_back(a);
    }
    if (actions_.empty()) actions_ = synth::AllActions();
    num_ = synth_.num_motions;
    if (options.max_motions > 0)
      num_ = std::min<int64_t>(num_, options.max_motions);
  }

  int64_t NumItems() const override { return num_; }
  std::string ItemName(int64_t i) const override {
    return std::string("synthetic:") +
           synth::ActionName(actions_[i % actions_.size()]) + ":" +
           std::to_string(synth_.seed + i);
  }

  LoadedItem Load(int64_t i) const override {
    // Clip i has action i mod n and seed base + i, as GenerateSynthetic does.
    const synth::SynthMotion s = synth::GenerateOne(
        actions_[i % actions_.size()], synth_.seed + i, synth_);
    char name[64];
    std::snprintf(name,
                  sizeof(name),
                  "%s-%04lld",
                  s.action_name.c_str(),
                  static_cast<long long>(i));
    LoadedItem item;
    LoadedMotion m;
    m.record = MakeRecord(name, ItemName(i), s.joints, options_.foot_threshold);
    for (const synth::SynthCaption& c : s.captions)
      m.record.captions.push_back({c.text, c.JoinedTokens(), 0, 0});
    m.content = s.action_name;
    if (s.parameters.step_frequency_hz > 0)
      m.record.step_frequency =
          static_cast<float>(s.parameters.step_frequency_hz);
    item.motions.push_back(m);
    if (options_.mirror)
      item.motions.push_back(
          MirrorMotion(m, s.joints, options_.foot_threshold));
    return item;
  }

 private:
  IngestOptions options_;
  synth::SynthOptions synth_;
  std::vector<synth::Action> actions_;
  int64_t num_ = 0;
};

}  // namespace

std::unique_ptr<IngestSource> MakeSyntheticSource(const IngestOptions& options,
                                                  uint64_t seed) {
  return std::make_unique<SyntheticSource>(options, seed);
}

}  // namespace comand::stages
