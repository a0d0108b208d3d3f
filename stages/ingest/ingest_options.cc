#include "stages/ingest/ingest_options.h"

#include <cmath>

#include "pipeline/core/error.h"

namespace comand::stages {

void IngestOptions::Check(const ConfigNode& n) const {
  CheckOneOf(n, "source", source, {"synthetic", "bvh", "humanml3d"});
  if (source != "synthetic" && root.empty()) {
    throw InputError(n.SourceOf("root"),
                     n.KeyPath("root"),
                     "required for source '" + source + "'");
  }
  CheckGe(n, "min_frames", min_frames, 2);
  CheckGe(n, "max_frames", max_frames, min_frames);
  CheckGe(n, "max_motions", max_motions, 0);
  CheckGe(n, "max_skipped_fraction", max_skipped_fraction, 0);
  CheckLe(n, "max_skipped_fraction", max_skipped_fraction, 1);
  CheckGt(n, "foot_threshold", foot_threshold, 0);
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
  IngestOptions o;
  n.Read("source", &o.source);
  n.Read("root", &o.root);
  n.Read("mirror", &o.mirror);
  n.Read("min_frames", &o.min_frames);
  n.Read("max_frames", &o.max_frames);
  n.Read("split_long", &o.split_long);
  n.Read("max_motions", &o.max_motions);
  n.Read("max_skipped_fraction", &o.max_skipped_fraction);
  n.Read("foot_threshold", &o.foot_threshold);
  n.Read("split_fractions", &o.split_fractions);
  n.RejectUnknownKeys({"source",
                       "root",
                       "mirror",
                       "min_frames",
                       "max_frames",
                       "split_long",
                       "max_motions",
                       "max_skipped_fraction",
                       "foot_threshold",
                       "split_fractions",
                       "bvh",
                       "synthetic"});
  o.Check(n);

  const ConfigNode bvh = n.Child("bvh");
  bvh.Read("mapping", &o.bvh.mapping);
  bvh.Read("mapping_spec", &o.bvh.mapping_spec);
  bvh.Read("scale", &o.bvh.scale);
  bvh.RejectUnknownKeys({"mapping", "mapping_spec", "scale"});
  o.bvh.Check(bvh.source(), "ingest.bvh");

  const ConfigNode syn = n.Child("synthetic");
  syn.Read("num_motions", &o.synthetic.num_motions);
  syn.Read("min_seconds", &o.synthetic.min_seconds);
  syn.Read("max_seconds", &o.synthetic.max_seconds);
  syn.Read("actions", &o.synthetic.actions);
  syn.Read("random_placement", &o.synthetic.random_placement);
  syn.RejectUnknownKeys({"num_motions",
                         "min_seconds",
                         "max_seconds",
                         "actions",
                         "random_placement"});
  CheckGt(syn, "num_motions", o.synthetic.num_motions, 0);
  CheckGe(syn, "min_seconds", o.synthetic.min_seconds, 2);
  CheckLe(syn, "max_seconds", o.synthetic.max_seconds, 10);
  CheckGe(syn, "max_seconds", o.synthetic.max_seconds, o.synthetic.min_seconds);
  o.synthetic.Check(syn.source());
  return o;
}

Json IngestOptions::ToJson() const {
  return {{"source", source},
          {"root", source == "synthetic" ? "" : root},
          {"mirror", mirror},
          {"min_frames", min_frames},
          {"max_frames", max_frames},
          {"split_long", split_long},
          {"max_motions", max_motions},
          {"max_skipped_fraction", max_skipped_fraction},
          {"foot_threshold", foot_threshold},
          {"split_fractions", split_fractions},
          {"bvh",
           {{"mapping", bvh.mapping},
            {"mapping_spec", bvh.mapping_spec},
            {"scale", bvh.scale}}},
          {"synthetic",
           {{"num_motions", synthetic.num_motions},
            {"min_seconds", synthetic.min_seconds},
            {"max_seconds", synthetic.max_seconds},
            {"actions", synthetic.actions},
            {"random_placement", synthetic.random_placement}}}};
}

}  // namespace comand::stages
