#include "stages/clusters/cluster_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "pipeline/core/frame_rate.h"

namespace comand::clusters {
namespace {

constexpr const char* kEnDash = "\xe2\x80\x93";

std::string Fixed(double v, int decimals) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", decimals, v);
  return b;
}

}  // namespace

double WindowStart(int64_t window) { return static_cast<double>(window); }

double WindowEnd(int64_t window, int64_t frames) {
  return std::min(static_cast<double>(window + 1),
                  static_cast<double>(frames) / kFramesPerSecond);
}

std::string FormatSeconds(double seconds) {
  std::string s = Fixed(seconds, 2);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string LabelsTsv(const std::vector<WindowRow>& rows,
                      const std::vector<std::string>& names) {
  std::ostringstream out;
  out << "motion\twindow\tstart_s\tend_s\tcluster\tcluster_name\tdistance\t"
         "outlier\n";
  for (const WindowRow& r : rows) {
    out << r.name << '\t' << r.window << '\t'
        << FormatSeconds(WindowStart(r.window)) << '\t'
        << FormatSeconds(WindowEnd(r.window, r.frames)) << '\t' << r.cluster
        << '\t' << names[r.cluster] << '\t' << Fixed(r.distance, 4) << '\t'
        << (r.outlier ? 1 : 0) << '\n';
  }
  return out.str();
}

std::string MergeSegments(const std::vector<WindowRow>& windows,
                          const std::vector<std::string>& names) {
  std::string out;
  for (size_t i = 0; i < windows.size();) {
    size_t end = i + 1;
    while (end < windows.size() && windows[end].cluster == windows[i].cluster)
      ++end;
    const WindowRow& last = windows[end - 1];
    out += (out.empty() ? "" : ", ") + names[windows[i].cluster] + " " +
           FormatSeconds(WindowStart(windows[i].window)) + kEnDash +
           FormatSeconds(WindowEnd(last.window, last.frames)) + " s";
    i = end;
  }
  return out;
}

std::string MotionsTsv(const std::vector<WindowRow>& rows,
                       const std::vector<std::string>& names) {
  std::ostringstream out;
  out << "motion\tframes\tseconds\tsegments\n";
  for (size_t i = 0; i < rows.size();) {
    size_t end = i + 1;
    while (end < rows.size() && rows[end].motion == rows[i].motion) ++end;
    const std::vector<WindowRow> motion(rows.begin() + i, rows.begin() + end);
    out << rows[i].name << '\t' << rows[i].frames << '\t'
        << FormatSeconds(static_cast<double>(rows[i].frames) / kFramesPerSecond)
        << '\t' << MergeSegments(motion, names) << '\n';
    i = end;
  }
  return out.str();
}

std::string Table1Markdown(const std::string& title,
                           const std::vector<Table1Row>& rows,
                           double name_quality,
                           int64_t matched,
                           int64_t with_verb) {
  std::ostringstream md;
  md << "# " << title << "\n\n"
     << "| id | name | size | outliers | dominant label | share | mixed | "
        "nearest sample |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Table1Row& r : rows) {
    const bool labelled = !r.label.empty();
    md << "| " << r.id << " | " << r.name << " | " << r.inliers << " | "
       << r.outliers << " | " << (labelled ? r.label : "—") << " | "
       << (labelled ? Fixed(100 * r.share, 0) + "%" : "—") << " | "
       << (labelled && r.mixed ? "mixed" : "") << " | ";
    if (!r.picture.empty())
      md << "![cluster " << r.id << "](" << r.picture << ")";
    md << " |\n";
  }
  md << "\nsize: inliers; mixed: the dominant label covers under 50% of the "
        "inliers.\n\n**name quality**: ";
  if (std::isnan(name_quality)) {
    md << "n/a (no labels)\n";
  } else {
    md << Fixed(name_quality, 3) << " (" << matched << " of " << with_verb
       << " clusters are named with the verb of their dominant label)\n";
  }
  return md.str();
}

}  // namespace comand::clusters
