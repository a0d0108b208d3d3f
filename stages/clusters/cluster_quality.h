#pragma once
// The clusters stage's quality figures (models.md §6): agreement of a
// clustering with the labels over a chosen set of windows (clusters.score:
// every clustered window, or the test-split motions' windows; optionally
// inliers only), each cluster's dominant label, and the name quality (does a
// cluster's name start with the verb of its dominant label?).

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/json_io.h"

namespace comand::clusters {

// NMI, ARI and purity (stages/kmeans/label_metrics.h); NaN when no window of
// the set is labelled.
struct Scores {
  double nmi = NAN, ari = NAN, purity = NAN;
};

// The scores of the windows i with keep[i] != 0 (keep: [N], or empty for
// all): assignment [N] cluster ids, truth [N] label ids (< 0: unlabelled).
Scores ScoreWindows(const std::vector<int32_t>& assignment,
                    const std::vector<int32_t>& truth,
                    const std::vector<uint8_t>& keep);

// {"nmi", "ari", "purity"}: numbers, null for NaN.
Json ScoresJson(const Scores& scores);

// The most frequent label of a cluster's inlier windows.
struct DominantLabel {
  int32_t label = -1;   // label id; -1 when no inlier is labelled
  int64_t count = 0;    // inliers carrying it
  int64_t inliers = 0;  // the cluster's inliers (labelled or not)
  double share = NAN;   // count / inliers; NaN without inliers
  bool mixed = false;   // share < 0.5
};

// Per cluster 0..k-1 the dominant label among the windows with
// inlier[i] != 0 (inlier: [N], or empty for all); ties go to the lowest id.
std::vector<DominantLabel> DominantLabels(
    const std::vector<int32_t>& assignment,
    const std::vector<int32_t>& label,
    const std::vector<uint8_t>& inlier,
    int k);

// The verb of each cluster's dominant label (dominant: [k]): the most
// frequent verb label (verb: [N] ids into verb_names, < 0 none; ties to the
// lowest id) among the cluster's inliers that carry the dominant label
// (label: [N] ids into label_names); where none has a verb label, the
// label name's LabelHeadWord. "" for a cluster without a dominant label.
std::vector<std::string> DominantVerbs(
    const std::vector<int32_t>& assignment,
    const std::vector<int32_t>& label,
    const std::vector<int32_t>& verb,
    const std::vector<uint8_t>& inlier,
    const std::vector<DominantLabel>& dominant,
    const std::vector<std::string>& label_names,
    const std::vector<std::string>& verb_names);

// The verb of a cluster name: its first word with a duplicate suffix
// ("walk-2" -> "walk") stripped, lower-case: "wave right hand-2" -> "wave".
std::string NameVerb(const std::string& name);

// The verb of a label name, when the source has no verb label: its first
// word at '_', '-' or ' ' ("jumping_jack" -> "jumping", "kick_left" ->
// "kick").
std::string LabelHeadWord(const std::string& label);

// True when a and b are the same lemma: equal, or one is a regular
// inflection of the other (-s, -es, -ies, -ed, -d, -ing, with a dropped e or a
// doubled final consonant: "jump"/"jumping", "wave"/"waving",
// "run"/"running", "carry"/"carries").
bool SameLemma(const std::string& a, const std::string& b);

// The name quality: the share of clusters whose NameVerb(name) has the
// SameLemma as their dominant label's verb, over the clusters that have a
// verb (verbs[c] not empty); share is NaN when none has one.
struct NameQuality {
  double share = NAN;
  int64_t matched = 0, with_verb = 0;
};
NameQuality ScoreNames(const std::vector<std::string>& names,
                       const std::vector<std::string>& verbs);

}  // namespace comand::clusters
