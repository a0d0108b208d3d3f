#include "stages/clusters/cluster_naming.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace comand::clusters {
namespace {

// Words that say nothing about the action.
const std::set<std::string> kStopWords = {
    "person", "man",     "woman",    "someone", "somebody", "human", "figure",
    "people", "guy",     "lady",     "one",     "a",        "an",    "the",
    "and",    "then",    "with",     "his",     "her",      "their", "its",
    "way",    "manner",  "time",     "while",   "be",       "do",    "go",
    "start",  "begin",   "continue", "perform", "make",     "take",  "get",
    "have",   "several", "some"};

// Body parts and objects a name may carry (evaluation.md's Body_VIP and a few
// objects).
const std::set<std::string> kBodyParts = {
    "arm",   "arms",   "hand",  "hands", "leg",  "legs", "foot",  "feet",
    "head",  "knee",   "knees", "hip",   "hips", "body", "waist", "shoulder",
    "elbow", "finger", "fist",  "chest", "back", "ball", "chair", "air"};

struct Term {
  std::string word, pos;
};

std::vector<Term> Terms(const std::string& tokens) {
  std::vector<Term> out;
  std::stringstream ss(tokens);
  for (std::string tok; ss >> tok;) {
    const size_t slash = tok.rfind('/');
    if (slash == std::string::npos || slash == 0) continue;
    Term t{tok.substr(0, slash), tok.substr(slash + 1)};
    for (char& c : t.word)
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (kStopWords.count(t.word)) continue;
    if (t.pos != "VERB" && t.pos != "NOUN" && t.pos != "ADJ" && t.pos != "ADV")
      continue;
    out.push_back(t);
  }
  return out;
}

std::string Key(const Term& t) { return t.word + "/" + t.pos; }

// Window counts of the terms of each cluster and overall, and cluster sizes.
struct TermCounts {
  std::vector<std::map<std::string, double>> in_cluster;  // term -> windows
  std::map<std::string, double> overall;
  // The same with each window counting the share of its motion's captions
  // that hold the term: "a person bows" twice and "bends forward in a bow"
  // once make bow 2/3 and bend 1/3, where presence alone ties them.
  std::vector<std::map<std::string, double>> share_in_cluster;
  std::map<std::string, double> share_overall;
  std::vector<double> size;
};

// Per term of `captions`, the share of the captions that hold it.
std::map<std::string, double> CaptionShares(
    const std::vector<std::string>& captions) {
  std::map<std::string, double> share;
  for (const std::string& caption : captions) {
    std::set<std::string> terms;
    for (const Term& t : Terms(caption)) terms.insert(Key(t));
    for (const std::string& t : terms) share[t] += 1.0 / captions.size();
  }
  return share;
}

// Counts, per cluster, the windows whose captions contain each term.
TermCounts CountTerms(
    const std::vector<int32_t>& assignment,
    int k,
    const std::vector<const std::vector<std::string>*>& window_captions) {
  TermCounts counts;
  counts.in_cluster.resize(k);
  counts.share_in_cluster.resize(k);
  counts.size.assign(k, 0.0);
  // Terms of a motion's captions, computed once per distinct caption list.
  std::map<const std::vector<std::string>*, std::map<std::string, double>>
      cache;
  for (size_t i = 0; i < assignment.size(); ++i) {
    const int c = assignment[i];
    counts.size[c] += 1;
    auto it = cache.find(window_captions[i]);
    if (it == cache.end())
      it = cache.emplace(window_captions[i], CaptionShares(*window_captions[i]))
               .first;
    for (const auto& [t, share] : it->second) {
      counts.in_cluster[c][t] += 1;
      counts.overall[t] += 1;
      counts.share_in_cluster[c][t] += share;
      counts.share_overall[t] += share;
    }
  }
  return counts;
}

// Whether `term` ("word/POS") has part of speech `pos` ("/VERB").
bool HasPos(const std::string& term, const char* pos) {
  const size_t len = std::char_traits<char>::length(pos);
  return term.size() > len && term.compare(term.size() - len, len, pos) == 0;
}

// The word of a "word/POS" term.
std::string WordOf(const std::string& term) {
  return term.substr(0, term.rfind('/'));
}

// Names non-empty cluster `c` of `n` windows: its verb (the best-scoring, else
// the most frequent), a side and a body part when most members say so.
ClusterName NameCluster(const TermCounts& counts, int c, size_t n) {
  ClusterName out;
  const std::map<std::string, double>& terms = counts.in_cluster[c];
  const double size = counts.size[c];
  std::vector<std::pair<double, std::string>> scored, verbs;
  // Scores, side and body part from the caption shares; `mixed` from
  // presence.
  for (const auto& [term, share] : counts.share_in_cluster[c]) {
    const double pc = share / size,
                 p = counts.share_overall.at(term) / static_cast<double>(n);
    if (HasPos(term, "/VERB")) verbs.push_back({pc, term});
    if (pc > p) scored.push_back({pc * std::log(pc / p), term});
  }
  // Best first; ties broken by the term so the order is deterministic.
  auto by_score = [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  };
  std::sort(scored.begin(), scored.end(), by_score);
  std::sort(verbs.begin(), verbs.end(), by_score);
  for (size_t i = 0; i < scored.size() && out.top_words.size() < 5; ++i) {
    // "punch" as a VERB and as a NOUN counts once.
    const std::string w = WordOf(scored[i].second);
    if (std::find(out.top_words.begin(), out.top_words.end(), w) ==
        out.top_words.end()) {
      out.top_words.push_back(w);
    }
  }
  std::string verb;
  for (const auto& [score, term] : scored) {
    if (HasPos(term, "/VERB")) {
      verb = term;
      break;
    }
  }
  if (verb.empty() && !verbs.empty()) verb = verbs[0].second;
  const double verb_share = verb.empty() ? 0.0 : terms.at(verb) / size;
  out.mixed = verb_share < 0.5;
  std::string name = verb.empty()
                         ? (out.top_words.empty() ? "motion" : out.top_words[0])
                         : WordOf(verb);
  const std::map<std::string, double>& shares = counts.share_in_cluster[c];
  auto share = [&](const std::string& word) {
    double best = 0;
    for (const char* pos : {"/ADJ", "/ADV", "/NOUN"}) {
      const auto it = shares.find(word + pos);
      if (it != shares.end()) best = std::max(best, it->second / size);
    }
    return best;
  };
  const double left = share("left"), right = share("right");
  if (left >= 0.5 && left >= 2 * right) name += " left";
  if (right >= 0.5 && right >= 2 * left) name += " right";
  for (const auto& [score, term] : scored) {
    if (HasPos(term, "/NOUN") && kBodyParts.count(WordOf(term)) &&
        shares.at(term) / size >= 0.5) {
      name += " " + WordOf(term);
      break;
    }
  }
  out.name = name;
  return out;
}

}  // namespace

std::vector<ClusterName> NameClusters(
    const std::vector<int32_t>& assignment,
    int k,
    const std::vector<const std::vector<std::string>*>& window_captions) {
  const TermCounts counts = CountTerms(assignment, k, window_captions);
  std::vector<ClusterName> names(k);
  std::map<std::string, int> seen;
  for (int c = 0; c < k; ++c) {
    ClusterName& out = names[c];
    if (counts.size[c] == 0) {
      out.name = "empty";
      out.mixed = true;
    } else {
      out = NameCluster(counts, c, assignment.size());
    }
    const int count = ++seen[out.name];
    if (count > 1) out.name += "-" + std::to_string(count);
  }
  return names;
}

}  // namespace comand::clusters
