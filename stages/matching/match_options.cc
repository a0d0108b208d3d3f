#include "stages/matching/match_options.h"

namespace comand::matching {

const OptionList<MatchOptions>& MatchOptionFields() {
  using O = MatchOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION_KEY(O,
                                 trees,
                                 "flann_trees",
                                 "randomized kd-trees in the FLANN index")
                   .Ge(1))
          .Add(
              COMAND_OPTION_KEY(
                  O, checks, "flann_checks", "leaves visited per query (FLANN)")
                  .Ge(1))
          .Add(COMAND_OPTION_KEY(
              O, exact, "match_exact", "exact brute force instead of FLANN"))
          .Add(COMAND_OPTION_KEY(O,
                                 k,
                                 "match_k",
                                 "candidates of stochastic matching (1: plain)")
                   .Ge(1));
  return list;
}

void MatchOptions::Check(const ConfigNode& node) const {
  MatchOptionFields().CheckRanges(*this, node);
}

MatchOptions ReadMatchOptions(const ConfigNode& node) {
  return MatchOptionFields().Read(node, /*reject_unknown=*/false);
}

}  // namespace comand::matching
