#include "stages/evaluate/evaluate_options.h"

namespace comand::evaluate {

EvaluateOptions ReadEvaluateOptions(const ConfigNode& n) {
  EvaluateOptions o;
  n.Read("replications", &o.replications);
  n.Read("crops_per_item", &o.crops_per_item);
  n.Read("batch_size", &o.batch_size);
  n.RejectUnknownKeys({"replications", "crops_per_item", "batch_size"});
  CheckGe(n, "replications", static_cast<double>(o.replications), 1);
  CheckGe(n, "crops_per_item", static_cast<double>(o.crops_per_item), 1);
  CheckGe(n, "batch_size", static_cast<double>(o.batch_size), 1);
  return o;
}

}  // namespace comand::evaluate
