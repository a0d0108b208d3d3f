#pragma once
// Names for action clusters from the captions of their windows' motions (the
// paper named its 30 clusters by hand; architecture.md §1, issue #5).
//
// A term is a lemma with its POS tag ("kick/VERB", "hand/NOUN") from the
// HumanML3D tokens. For cluster c, p_c(t) is the mean over its windows of
// the share of the window's motion's captions that contain t, and p(t) the
// same over all clustered windows (so a verb two of three captions use
// outranks a synonym one uses). A term is distinctive for c when
// p_c(t) > p(t); its score is p_c(t) * log(p_c(t) / p(t)) (the term's
// contribution to the KL divergence of the cluster's term distribution from
// the whole set's). The side and body-part rules below use the same shares;
// `mixed` counts the windows with the verb in any caption.
//
// The name is the best-scoring verb (falling back to the most frequent verb),
// followed by a side ("left", "right", when one dominates: p_c >= 0.5 and at
// least twice the other) and a body part or object noun among the top terms
// ("wave right hand", "kick left leg", "walk"). A cluster is `mixed` when its
// top verb covers fewer than half of its windows. Names that several
// clusters get are suffixed in cluster-id order: walk, walk-2, walk-3.

#include <cstdint>
#include <string>
#include <vector>

namespace comand::clusters {

struct ClusterName {
  std::string name;                    // "wave right hand"
  std::vector<std::string> top_words;  // up to 5 distinctive lemmas, best first
  bool mixed = false;                  // no verb dominates
};

// `assignment` [N] cluster of each window (0..k-1); `window_captions` [N]
// the token strings ("word/POS ...") of the captions of each window's
// motion. Returns k names.
std::vector<ClusterName> NameClusters(
    const std::vector<int32_t>& assignment,
    int k,
    const std::vector<const std::vector<std::string>*>& window_captions);

}  // namespace comand::clusters
