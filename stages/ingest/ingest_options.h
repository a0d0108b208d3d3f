#pragma once
// Options of the ingest stage (config section `ingest`, architecture.md §5).

#include <string>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/mocap/bvh_import.h"
#include "pipeline/core/options.h"
#include "pipeline/core/synth/synth.h"

namespace comand::stages {

struct IngestOptions {
  std::string source = "synthetic";  // synthetic | bvh | humanml3d
  std::string root;  // data folder for bvh and humanml3d (relative to the cwd)
  bool mirror =
      false;  // bvh/synthetic: add mirrored copies; humanml3d: keep the M-clips
  int min_frames =
      40;  // feature frames: shorter motions are skipped (HumanML3D: 40)
  int max_frames = 199;    // feature frames: HumanML3D keeps T' < 200; longer
                           // bvh clips are cut into segments (split_long)
  bool split_long = true;  // bvh: cut long clips into segments, else skip them
  int max_motions =
      0;  // 0: all inputs; N: the first N (per split file for humanml3d)
  double max_skipped_fraction =
      0.5;  // the stage fails when more inputs than this are skipped
  double foot_threshold = 0.002;  // m^2, HumanML3D contact threshold
  std::vector<double> split_fractions = {
      0.8, 0.1, 0.1};             // train/val/test (bvh, synthetic)
  mocap::BvhImportOptions bvh;    // ingest.bvh.*
  synth::SynthOptions synthetic;  // ingest.synthetic.*

  // Throws InputError naming the config line and key of the first bad field.
  void Check(const ConfigNode& node) const;
  // The resolved options that determine the store (the stage's params):
  // `root` is "" for the synthetic source, which does not read it.
  Json ToJson() const;
};

// Reads the `ingest` section (absent keys keep their defaults) and checks it.
IngestOptions ReadIngestOptions(const ConfigNode& node);
// The fields of the `ingest` section and its `bvh` and `synthetic`
// sub-sections.
const OptionList<IngestOptions>& IngestOptionFields();
std::vector<OptionDoc> IngestOptionDocs();

}  // namespace comand::stages
