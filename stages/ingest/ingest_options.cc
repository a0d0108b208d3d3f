#include "stages/ingest/ingest_options.h"

#include <cmath>

#include "pipeline/core/error.h"

namespace comand::stages {

const OptionList<IngestOptions>& IngestOptionFields() {
  using O = IngestOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION(O, source, "where the motions come from")
                   .OneOf({"synthetic", "bvh", "humanml3d"}))
          .Add(COMAND_OPTION(O,
                             root,
                             "data folder for bvh and humanml3d (relative to "
                             "the cwd)")
                   .Documented("required unless source is synthetic"))
          .Add(COMAND_OPTION(O,
                             mirror,
                             "bvh/synthetic: add mirrored copies; humanml3d: "
                             "keep the M-clips"))
          .Add(COMAND_OPTION(O,
                             min_frames,
                             "feature frames: shorter motions are skipped "
                             "(HumanML3D: 40)")
                   .Ge(2))
          .Add(COMAND_OPTION(O,
                             max_frames,
                             "feature frames: HumanML3D keeps T' < 200; "
                             "longer bvh clips are cut (split_long)")
                   .Documented(">= min_frames"))
          .Add(COMAND_OPTION(O,
                             split_long,
                             "bvh: cut long clips into segments, else skip "
                             "them"))
          .Add(COMAND_OPTION(O,
                             max_motions,
                             "0: all inputs; N: the first N (per split file "
                             "for humanml3d)")
                   .Ge(0))
          .Add(COMAND_OPTION(O,
                             max_skipped_fraction,
                             "the stage fails when more inputs than this are "
                             "skipped")
                   .Ge(0)
                   .Le(1))
          .Add(COMAND_OPTION(
                   O, foot_threshold, "m^2: HumanML3D contact threshold")
                   .Gt(0))
          .Add(COMAND_OPTION(O,
                             split_fractions,
                             "train/val/test fractions (bvh, synthetic)")
                   .Documented("3 fractions >= 0 summing to 1"))
          .Section("bvh", &O::bvh, mocap::BvhImportOptionFields())
          .Section("synthetic", &O::synthetic, synth::SynthOptionFields())
          .Checked([](const O& o, const ConfigNode& n) { o.Check(n); })
          .Params([](const O& o, Json* params) {
            // The synthetic source does not read `root`.
            if (o.source == "synthetic") (*params)["root"] = "";
          });
  return list;
}

std::vector<OptionDoc> IngestOptionDocs() {
  return IngestOptionFields().Docs("ingest");
}

void IngestOptions::Check(const ConfigNode& n) const {
  IngestOptionFields().CheckRanges(*this, n);
  if (source != "synthetic" && root.empty()) {
    throw InputError(n.SourceOf("root"),
                     n.KeyPath("root"),
                     "required for source '" + source + "'");
  }
  CheckGe(n, "max_frames", max_frames, min_frames);
  if (split_fractions.size() != 3) {
    throw InputError(n.SourceOf("split_fractions"),
                     n.KeyPath("split_fractions"),
                     "expected 3 fractions [train, val, test], got " +
                         std::to_string(split_fractions.size()));
  }
  double sum = 0;
  for (double f : split_fractions) {
    CheckGe(n, "split_fractions", f, 0);
    sum += f;
  }
  if (std::abs(sum - 1.0) > 1e-6) {
    throw InputError(n.SourceOf("split_fractions"),
                     n.KeyPath("split_fractions"),
                     "must sum to 1, got " + std::to_string(sum));
  }
}

IngestOptions ReadIngestOptions(const ConfigNode& n) {
  return IngestOptionFields().Read(n);
}

Json IngestOptions::ToJson() const {
  return IngestOptionFields().ToJson(*this);
}

}  // namespace comand::stages
