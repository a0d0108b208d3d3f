#include "stages/evaluate/evaluate_options.h"

namespace comand::evaluate {

EvaluateOptions ReadEvaluateOptions(const ConfigNode& n) {
  EvaluateOptions o;
  n.Read("replications", &o.replications);
  n.Read("crops_per_item", &o.crops_per_item);
  n.Read("batch_size", &o.batch_size);
  MultiActionOptions& m = o.multiaction;
  n.Read("multiaction", &m.enabled);
  n.Read("multiaction_sequences", &m.sequences);
  n.Read("multiaction_min_share", &m.min_share);
  n.Read("classifier_steps", &m.classifier_steps);
  n.Read("classifier_hidden", &m.classifier_hidden);
  n.RejectUnknownKeys({"replications",
                       "crops_per_item",
                       "batch_size",
                       "multiaction",
                       "multiaction_sequences",
                       "multiaction_min_share",
                       "classifier_steps",
                       "classifier_hidden"});
  CheckGe(n, "multiaction_sequences", static_cast<double>(m.sequences), 1);
  CheckGe(n, "multiaction_min_share", m.min_share, 0.0);
  CheckLe(n, "multiaction_min_share", m.min_share, 1.0);
  CheckGe(n, "classifier_steps", static_cast<double>(m.classifier_steps), 1);
  CheckGe(n, "classifier_hidden", static_cast<double>(m.classifier_hidden), 1);
  CheckGe(n, "replications", static_cast<double>(o.replications), 1);
  CheckGe(n, "crops_per_item", static_cast<double>(o.crops_per_item), 1);
  CheckGe(n, "batch_size", static_cast<double>(o.batch_size), 1);
  return o;
}

}  // namespace comand::evaluate
