#include "stages/evaluate/multiaction_table.h"

#include <cstdio>
#include <sstream>

namespace comand::report {
namespace {

std::string Fixed(const Json& v, int digits) {
  if (!v.is_number()) return "–";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v.get<double>());
  return buf;
}

}  // namespace

std::string FormatMultiActionTable(const Json& m) {
  std::ostringstream s;
  s << "# Multi-action composition (automatic counterpart of Table 2)\n\n";
  if (m.contains("skipped")) {
    s << "Not scored: " << m["skipped"].get<std::string>() << ".\n";
    return s.str();
  }
  s << "Each action lasts " << Fixed(m.value("segment_seconds", Json()), 1)
    << " s. COMAND: one cluster segment per action, one L2M decode. "
    << "Cross-fade: real clips of the same actions with a "
    << Fixed(m.value("fade_seconds", Json()), 1)
    << " s linear cross-fade. Transition jerk: mean jerk within 0.25 s of a "
       "boundary over the within-segment mean (1 = seamless). Foot skating: "
       "mean horizontal speed of feet below 5 cm (m/s).\n\n"
    << "| actions | method | segment acc. | sequence acc. | transition jerk "
       "| foot skating (m/s) | foot contact |\n"
    << "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Json& row : m.value("settings", Json::array())) {
    for (const char* method : {"comand", "crossfade"}) {
      if (!row.contains(method)) continue;
      const Json& r = row[method];
      s << "| " << row.value("actions_per_sequence", 0) << " | " << method
        << " | " << Fixed(r.value("segment_accuracy", Json()), 3) << " | "
        << Fixed(r.value("sequence_accuracy", Json()), 3) << " | "
        << Fixed(r.value("transition_jerk", Json()), 2) << " | "
        << Fixed(r.value("foot_skating", Json()), 3) << " | "
        << Fixed(r.value("foot_contact_share", Json()), 2) << " |\n";
    }
  }
  if (m.contains("classifier")) {
    const Json& c = m["classifier"];
    s << "\nClassifier: " << c.value("model", std::string("?")) << ", "
      << c.value("train_windows", 0) << " training windows of "
      << c.value("labels", Json::array()).size()
      << " labels; training accuracy "
      << Fixed(c.value("train_accuracy", Json()), 3)
      << ", held-out (val + test motions) "
      << Fixed(c.value("heldout_accuracy", Json()), 3) << ".\n";
  }
  if (m.contains("actions")) {
    s << "\nActions (cluster: name, dominant label, share):";
    for (const Json& a : m["actions"]) {
      s << " " << a.value("cluster", -1) << ": "
        << a.value("name", std::string()) << " ("
        << a.value("label", std::string()) << ", "
        << Fixed(a.value("share", Json()), 2) << ");";
    }
    s << "\n";
  }
  return s.str();
}

}  // namespace comand::report
