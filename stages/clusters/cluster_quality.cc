#include "stages/clusters/cluster_quality.h"

#include <cctype>
#include <map>

#include <glog/logging.h>

#include "stages/kmeans/label_metrics.h"

namespace comand::clusters {

Scores ScoreWindows(const std::vector<int32_t>& assignment,
                    const std::vector<int32_t>& truth,
                    const std::vector<uint8_t>& keep) {
  CHECK_EQ(assignment.size(), truth.size());
  CHECK(keep.empty() || keep.size() == truth.size());
  std::vector<int32_t> a, t;
  if (keep.empty()) {
    a = assignment;
    t = truth;
  } else {
    for (size_t i = 0; i < truth.size(); ++i) {
      if (!keep[i]) continue;
      a.push_back(assignment[i]);
      t.push_back(truth[i]);
    }
  }
  Scores s;
  bool any = false;
  for (int32_t v : t) any = any || v >= 0;
  if (!any) return s;
  s.nmi = NormalizedMutualInfo(a, t);
  s.ari = AdjustedRandIndex(a, t);
  s.purity = Purity(a, t);
  return s;
}

Json ScoresJson(const Scores& s) {
  auto v = [](double x) { return std::isnan(x) ? Json(nullptr) : Json(x); };
  return {{"nmi", v(s.nmi)}, {"ari", v(s.ari)}, {"purity", v(s.purity)}};
}

std::vector<DominantLabel> DominantLabels(
    const std::vector<int32_t>& assignment,
    const std::vector<int32_t>& label,
    const std::vector<uint8_t>& inlier,
    int k) {
  CHECK_EQ(assignment.size(), label.size());
  CHECK(inlier.empty() || inlier.size() == label.size());
  std::vector<std::map<int32_t, int64_t>> counts(k);
  std::vector<DominantLabel> out(k);
  for (size_t i = 0; i < assignment.size(); ++i) {
    if (!inlier.empty() && !inlier[i]) continue;
    ++out[assignment[i]].inliers;
    if (label[i] >= 0) ++counts[assignment[i]][label[i]];
  }
  for (int c = 0; c < k; ++c) {
    for (const auto& [id, count] :
         counts[c]) {  // ascending id: ties to the lowest
      if (count > out[c].count) {
        out[c].label = id;
        out[c].count = count;
      }
    }
    if (out[c].inliers > 0) {
      out[c].share = static_cast<double>(out[c].count) / out[c].inliers;
      out[c].mixed = out[c].share < 0.5;
    }
  }
  return out;
}

std::vector<std::string> DominantVerbs(
    const std::vector<int32_t>& assignment,
    const std::vector<int32_t>& label,
    const std::vector<int32_t>& verb,
    const std::vector<uint8_t>& inlier,
    const std::vector<DominantLabel>& dominant,
    const std::vector<std::string>& label_names,
    const std::vector<std::string>& verb_names) {
  const int k = static_cast<int>(dominant.size());
  std::vector<std::map<int32_t, int64_t>> counts(k);
  for (size_t i = 0; i < assignment.size(); ++i) {
    const int c = assignment[i];
    if ((!inlier.empty() && !inlier[i]) || label[i] != dominant[c].label ||
        label[i] < 0 || verb[i] < 0 ||
        verb[i] >= static_cast<int32_t>(verb_names.size()))
      continue;
    ++counts[c][verb[i]];
  }
  std::vector<std::string> out(k);
  for (int c = 0; c < k; ++c) {
    const int32_t l = dominant[c].label;
    if (l < 0 || l >= static_cast<int32_t>(label_names.size())) continue;
    int64_t best = 0;
    for (const auto& [id, count] : counts[c]) {
      if (count > best) {
        best = count;
        out[c] = verb_names[id];
      }
    }
    if (out[c].empty()) out[c] = LabelHeadWord(label_names[l]);
  }
  return out;
}

namespace {

std::string Lower(std::string s) {
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool IsVowel(char c) {
  return std::string("aeiou").find(c) != std::string::npos;
}

// Whether `word` is a regular inflection of `lemma` (or equal to it).
bool Inflects(const std::string& lemma, const std::string& word) {
  if (lemma.empty()) return false;
  if (word == lemma) return true;
  const char last = lemma.back();
  std::vector<std::string> forms = {
      lemma + "s", lemma + "es", lemma + "ed", lemma + "ing"};
  if (last == 'e') {
    const std::string stem = lemma.substr(0, lemma.size() - 1);
    forms.push_back(lemma + "d");
    forms.push_back(stem + "ing");
  }
  if (last == 'y' && lemma.size() > 1 && !IsVowel(lemma[lemma.size() - 2])) {
    const std::string stem = lemma.substr(0, lemma.size() - 1);
    forms.push_back(stem + "ies");
    forms.push_back(stem + "ied");
  }
  if (!IsVowel(last) && last != 'w' && last != 'x' && last != 'y') {
    forms.push_back(lemma + last + "ing");  // run -> running
    forms.push_back(lemma + last + "ed");   // hop -> hopped
  }
  for (const std::string& f : forms) {
    if (f == word) return true;
  }
  return false;
}

}  // namespace

std::string NameVerb(const std::string& name) {
  std::string s = Lower(name);
  const size_t dash = s.rfind('-');
  if (dash != std::string::npos && dash + 1 < s.size() &&
      s.find_first_not_of("0123456789", dash + 1) == std::string::npos) {
    s = s.substr(0, dash);
  }
  return s.substr(0, s.find(' '));
}

std::string LabelHeadWord(const std::string& label) {
  const std::string s = Lower(label);
  return s.substr(0, s.find_first_of("_- "));
}

bool SameLemma(const std::string& a, const std::string& b) {
  const std::string x = Lower(a), y = Lower(b);
  return Inflects(x, y) || Inflects(y, x);
}

NameQuality ScoreNames(const std::vector<std::string>& names,
                       const std::vector<std::string>& verbs) {
  CHECK_EQ(names.size(), verbs.size());
  NameQuality q;
  for (size_t c = 0; c < names.size(); ++c) {
    if (verbs[c].empty()) continue;
    ++q.with_verb;
    q.matched += SameLemma(NameVerb(names[c]), verbs[c]) ? 1 : 0;
  }
  if (q.with_verb > 0)
    q.share = static_cast<double>(q.matched) / static_cast<double>(q.with_verb);
  return q;
}

}  // namespace comand::clusters
