#pragma once
// Options of latent matching (models.md §5). They live in the `generate`
// config section: generate.flann_trees, generate.flann_checks,
// generate.match_exact, generate.match_k.

#include "pipeline/core/config.h"
#include "pipeline/core/options.h"

namespace comand::matching {

struct MatchOptions {
  int trees = 4;       // flann_trees: randomized kd-trees in the FLANN index
  int checks = 1024;   // flann_checks: leaves visited per query (FLANN)
  bool exact = false;  // match_exact: exact brute force instead of FLANN
  int k = 5;           // match_k: candidates of stochastic matching (1: plain)
  // Throws InputError naming the config line and the key of `node` (the
  // section the options were read from, or ConfigNode::Detached("<what>")).
  void Check(const ConfigNode& node) const;
};

// The fields, with their documented key prefixes (flann_trees, flann_checks,
// match_exact, match_k): a section that holds them embeds this list.
const OptionList<MatchOptions>& MatchOptionFields();

// Reads and checks the keys of MatchOptionFields() from `node` (absent keys
// keep their defaults). Other keys of `node` are left alone: the section that
// holds these keys rejects unknown keys itself.
MatchOptions ReadMatchOptions(const ConfigNode& node);

}  // namespace comand::matching
