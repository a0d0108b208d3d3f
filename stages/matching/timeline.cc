#include "stages/matching/timeline.h"

#include <algorithm>
#include <cstdlib>
#include <utility>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/json_io.h"

namespace comand::matching {
namespace {

std::string Quote(const std::string& s) { return "'" + s + "'"; }

std::string Trim(const std::string& s) {
  const char* ws = " \t\n\r";
  const size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

// Digits without the zeros that leave their value unchanged: leading ones of
// a whole part, trailing ones of a fraction.
std::string StripLeadingZeros(const std::string& digits) {
  const size_t first = digits.find_first_not_of('0');
  return first == std::string::npos ? "" : digits.substr(first);
}
std::string StripTrailingZeros(const std::string& digits) {
  return digits.substr(0, digits.find_last_not_of('0') + 1);  // npos + 1 = 0
}

// A time as written: sign, digits before and after the point.
struct Decimal {
  bool negative = false;
  std::string whole, fraction;
  double value = 0.0;
  // Round half up, exactly on the digits (only for value <= the maximum).
  int Rounded() const {
    const int w = whole.empty() ? 0 : std::atoi(whole.c_str());
    return w + (!fraction.empty() && fraction[0] >= '5' ? 1 : 0);
  }
  // -1, 0 or 1 as the written number is below, equal to or above `other`
  // (both >= 0). Exact on the digits, like Rounded(): the doubles would call
  // 1.49999999999999999999 equal to 1.5 although it rounds to 1, not 2.
  int Compare(const Decimal& other) const {
    const std::string a = StripLeadingZeros(whole);
    const std::string b = StripLeadingZeros(other.whole);
    if (a.size() != b.size()) return a.size() < b.size() ? -1 : 1;
    if (a != b) return a < b ? -1 : 1;
    // Fraction digits compare as text once trailing zeros are dropped.
    const std::string f = StripTrailingZeros(fraction);
    const std::string g = StripTrailingZeros(other.fraction);
    return f == g ? 0 : (f < g ? -1 : 1);
  }
};

// One item as written and as parsed.
struct Item {
  std::string text;  // trimmed
  int position = 0;  // from 1
  SlotKind kind = SlotKind::kBlank;
  int cluster = -1;
  std::string free_text;
  Decimal start, end;
  int start_s = 0, end_s = 0;
};

class Parser {
 public:
  Parser(const std::string& spec,
         const std::vector<std::string>& names,
         const std::string& source)
      : spec_(spec), names_(names), source_(source + " " + Quote(spec)) {}

  Timeline Parse() {
    if (Trim(spec_).empty())
      Fail("", "empty timeline: expected ACTION@START-END,...");
    std::vector<Item> items = Split();
    for (Item& item : items) ParseItem(&item);
    CheckOverlaps(&items);
    return Build(items);
  }

 private:
  [[noreturn]] void Fail(const std::string& field,
                         const std::string& problem) const {
    throw InputError(source_, field, problem);
  }
  [[noreturn]] void Fail(const Item& item, const std::string& problem) const {
    Fail("item " + std::to_string(item.position) + " " + Quote(item.text),
         problem);
  }

  // Items separated by commas outside double quotes (with \ escapes).
  std::vector<Item> Split() const {
    std::vector<Item> items;
    std::string current;
    bool quoted = false;
    auto flush = [&]() {
      Item item;
      item.text = Trim(current);
      item.position = static_cast<int>(items.size()) + 1;
      if (item.text.empty()) Fail(item, "empty item");
      items.push_back(item);
      current.clear();
    };
    for (size_t i = 0; i < spec_.size(); ++i) {
      const char c = spec_[i];
      if (quoted && c == '\\' && i + 1 < spec_.size()) {
        current += c;
        current += spec_[++i];
        continue;
      }
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        flush();
        continue;
      }
      current += c;
    }
    if (quoted) {
      Item item;
      item.text = Trim(current);
      item.position = static_cast<int>(items.size()) + 1;
      Fail(item, "unterminated quoted text: expected a closing \"");
    }
    flush();
    return items;
  }

  void ParseItem(Item* item) const {
    const std::string& t = item->text;
    size_t at = 0;
    if (t[0] == '"') {
      std::string text;
      size_t i = 1;
      for (; i < t.size() && t[i] != '"'; ++i) {
        if (t[i] == '\\' && i + 1 < t.size() &&
            (t[i + 1] == '"' || t[i + 1] == '\\')) {
          ++i;
        }
        text += t[i];
      }
      CHECK_LT(i, t.size());  // Split() saw the closing quote
      if (Trim(text).empty()) Fail(*item, "empty quoted text");
      at = t.find_first_not_of(" \t", i + 1);
      if (at == std::string::npos || t[at] != '@')
        Fail(*item, "expected @START-END after the quoted text");
      item->kind = SlotKind::kText;
      item->free_text = text;
    } else {
      at = t.find('@');
      if (at == std::string::npos)
        Fail(*item, "expected ACTION@START-END (no '@')");
      ResolveAction(Trim(t.substr(0, at)), item);
    }
    ParseTimes(t.substr(at + 1), item);
  }

  void ResolveAction(const std::string& action, Item* item) const {
    if (action.empty()) Fail(*item, "missing ACTION before '@'");
    if (action == "blank") {
      item->kind = SlotKind::kBlank;
      return;
    }
    const std::string prefix = "cluster:";
    if (action.compare(0, prefix.size(), prefix) == 0) {
      const std::string id = Trim(action.substr(prefix.size()));
      if (id.empty() || id.size() > 9 ||
          id.find_first_not_of("0123456789") != std::string::npos) {
        Fail(
            *item,
            "expected cluster:ID with ID a whole number, got " + Quote(action));
      }
      const int c = std::atoi(id.c_str());
      const int k = static_cast<int>(names_.size());
      if (c >= k) {
        Fail(*item,
             "cluster id " + id + " out of range: the cluster table has " +
                 std::to_string(k) + " clusters" +
                 (k > 0 ? " (ids 0-" + std::to_string(k - 1) + ")" : ""));
      }
      item->kind = SlotKind::kCluster;
      item->cluster = c;
      return;
    }
    std::vector<int> ids;
    for (size_t c = 0; c < names_.size(); ++c)
      if (names_[c] == action) ids.push_back(static_cast<int>(c));
    if (ids.empty()) {
      std::string known;
      for (const std::string& n : names_)
        known += (known.empty() ? "" : ", ") + Quote(n);
      Fail(*item,
           "unknown action " + Quote(action) +
               ": not blank, cluster:ID, a quoted text or a cluster name; "
               "the cluster names are " +
               (known.empty() ? "(none)" : known));
    }
    if (ids.size() > 1) {
      std::string list;
      for (int c : ids) list += (list.empty() ? "" : ", ") + std::to_string(c);
      Fail(*item,
           "ambiguous cluster name " + Quote(action) + ": clusters " + list +
               " share it; write cluster:ID");
    }
    item->kind = SlotKind::kCluster;
    item->cluster = ids[0];
  }

  // [-]digits[.digits] (or .digits) at *pos; false when there is none.
  static bool ReadDecimal(const std::string& s, size_t* pos, Decimal* out) {
    size_t i = *pos;
    Decimal d;
    if (i < s.size() && s[i] == '-') {
      d.negative = true;
      ++i;
    }
    while (i < s.size() && isdigit(static_cast<unsigned char>(s[i])))
      d.whole += s[i++];
    if (i < s.size() && s[i] == '.') {
      ++i;
      while (i < s.size() && isdigit(static_cast<unsigned char>(s[i])))
        d.fraction += s[i++];
    }
    if (d.whole.empty() && d.fraction.empty()) return false;
    d.value = std::strtod(s.substr(*pos, i - *pos).c_str(), nullptr);
    *pos = i;
    *out = d;
    return true;
  }

  void ParseTimes(const std::string& times, Item* item) const {
    const std::string s = Trim(times);
    auto skip = [&](size_t* p) {
      while (*p < s.size() && (s[*p] == ' ' || s[*p] == '\t')) ++*p;
    };
    size_t p = 0;
    bool ok = ReadDecimal(s, &p, &item->start);
    skip(&p);
    ok = ok && p < s.size() && s[p] == '-';
    ++p;
    skip(&p);
    ok = ok && ReadDecimal(s, &p, &item->end) && p == s.size();
    if (!ok) {
      Fail(*item,
           "expected START-END in seconds after '@' (e.g. 0-2.5), got " +
               Quote(s));
    }
    if (item->start.negative || item->end.negative)
      Fail(*item, "negative time: times count seconds from 0");
    if (item->end.Compare(item->start) <= 0)
      Fail(*item, "END must be greater than START, got " + s);
    if (item->end.value > kMaxTimelineSeconds) {
      Fail(*item,
           "END is past the longest timeline, " +
               std::to_string(kMaxTimelineSeconds) + " s");
    }
    item->start_s = item->start.Rounded();
    item->end_s = item->end.Rounded();
    if (item->end_s == item->start_s) {
      Fail(*item,
           "rounds to zero length: START and END both round to " +
               std::to_string(item->start_s) + " s (one latent per second)");
    }
  }

  // Sorts by start (then end, then position) and rejects any overlap.
  void CheckOverlaps(std::vector<Item>* items) const {
    std::sort(items->begin(), items->end(), [](const Item& a, const Item& b) {
      if (const int c = a.start.Compare(b.start)) return c < 0;
      if (const int c = a.end.Compare(b.end)) return c < 0;
      return a.position < b.position;
    });
    const Item* reach = nullptr;  // the item ending last so far
    for (const Item& item : *items) {
      if (reach != nullptr && item.start.Compare(reach->end) < 0) {
        const Item& later = item.position > reach->position ? item : *reach;
        const Item& other = item.position > reach->position ? *reach : item;
        Fail(later,
             "overlaps item " + std::to_string(other.position) + " " +
                 Quote(other.text));
      }
      if (reach == nullptr || item.end.Compare(reach->end) > 0) reach = &item;
    }
  }

  Timeline Build(const std::vector<Item>& items) const {
    Timeline timeline;
    int cursor = 0;
    auto add = [&](SlotKind kind, int value, int start, int end, int item) {
      timeline.segments.push_back({kind, value, start, end, item});
    };
    for (const Item& item : items) {
      CHECK_GE(item.start_s, cursor);  // rounding is monotone
      if (item.start_s > cursor)
        add(SlotKind::kBlank, -1, cursor, item.start_s, 0);
      int value = item.cluster;
      if (item.kind == SlotKind::kText) {
        value = static_cast<int>(timeline.texts.size());
        timeline.texts.push_back(item.free_text);
      }
      add(item.kind, value, item.start_s, item.end_s, item.position);
      cursor = item.end_s;
    }
    timeline.slots.resize(cursor);
    for (size_t s = 0; s < timeline.segments.size(); ++s) {
      const TimelineSegment& seg = timeline.segments[s];
      for (int t = seg.start; t < seg.end; ++t)
        timeline.slots[t] = {seg.kind, seg.value, static_cast<int>(s)};
    }
    return timeline;
  }

  const std::string& spec_;
  const std::vector<std::string>& names_;
  const std::string source_;
};

}  // namespace

Timeline ParseTimeline(const std::string& spec,
                       const std::vector<std::string>& cluster_names,
                       const std::string& source) {
  return Parser(spec, cluster_names, source).Parse();
}

std::vector<std::string> ReadClusterNames(const std::string& report_json) {
  const Json j = ReadJson(report_json);
  if (!j.is_object() || !j.contains("clusters") || !j["clusters"].is_array())
    throw InputError(report_json, "clusters", "expected an array of clusters");
  const Json& clusters = j["clusters"];
  const size_t k = clusters.size();
  std::vector<std::string> names(k);
  std::vector<bool> seen(k, false);
  for (size_t e = 0; e < k; ++e) {
    const std::string record = "clusters[" + std::to_string(e) + "]";
    const Json& c = clusters[e];
    if (!c.is_object() || !c.contains("id") || !c["id"].is_number_integer())
      throw InputError(report_json, record + ".id", "expected an integer id");
    const int64_t id = c["id"].get<int64_t>();
    if (id < 0 || id >= static_cast<int64_t>(k) || seen[id]) {
      throw InputError(report_json,
                       record + ".id",
                       "expected each id of 0-" + std::to_string(k - 1) +
                           " once, got " + std::to_string(id));
    }
    if (!c.contains("name") || !c["name"].is_string())
      throw InputError(report_json, record + ".name", "expected a string");
    seen[id] = true;
    names[id] = c["name"].get<std::string>();
  }
  return names;
}

}  // namespace comand::matching
