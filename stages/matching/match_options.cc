#include "stages/matching/match_options.h"

namespace comand::matching {

void MatchOptions::Check(const ConfigNode& node) const {
  CheckGe(node, "flann_trees", trees, 1);
  CheckGe(node, "flann_checks", checks, 1);
  CheckGe(node, "match_k", k, 1);
}

MatchOptions ReadMatchOptions(const ConfigNode& node) {
  MatchOptions options;
  node.Read("flann_trees", &options.trees);
  node.Read("flann_checks", &options.checks);
  node.Read("match_exact", &options.exact);
  node.Read("match_k", &options.k);
  options.Check(node);
  return options;
}

}  // namespace comand::matching
