#include "stages/evaluate/table3.h"

#include <cstdio>
#include <sstream>

#include "pipeline/core/error.h"

namespace comand::report {
namespace {

constexpr const char* kDash = "–";

std::string Fixed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

double Number(const Json& row,
              const std::string& key,
              const std::string& source,
              const std::string& method) {
  if (!row.contains(key) || !row[key].is_number())
    throw InputError(source, method + "." + key, "missing or not a number");
  return row[key].get<double>();
}

std::string Cell(const Json& row,
                 const std::string& key,
                 const std::string& source,
                 const std::string& method) {
  const double v = Number(row, key, source, method);
  const std::string ci_key = key + "_ci";
  if (!row.contains(ci_key)) return Fixed(v);
  return Fixed(v) + " ± " + Fixed(Number(row, ci_key, source, method));
}

// How a metrics.json key reads in the table.
std::string DisplayName(const std::string& key) {
  if (key == "real") return "Real (this run)";
  if (key == "comand") return "COMAND (this run)";
  if (key == "comand_matched") return "COMAND, after matching (this run)";
  return key;
}

Table3Row OurRow(const std::string& method,
                 const Json& row,
                 const std::string& source) {
  Table3Row out;
  out.method = DisplayName(method);
  if (!row.contains("r_precision") || !row["r_precision"].is_array() ||
      row["r_precision"].size() != 3)
    throw InputError(source, method + ".r_precision", "needs 3 values");
  const Json& rp = row["r_precision"];
  const Json ci = row.value("r_precision_ci", Json::array());
  for (int k = 0; k < 3; ++k) {
    std::string cell = Fixed(rp[k].get<double>());
    if (ci.is_array() && ci.size() == 3)
      cell += " ± " + Fixed(ci[k].get<double>());
    out.cells.push_back(cell);
  }
  out.cells.push_back(Cell(row, "fid", source, method));
  out.cells.push_back(Cell(row, "matching_score", source, method));
  out.cells.push_back(Cell(row, "diversity", source, method));
  if (row.contains("multimodality") &&
      !row.value("multimodality_measured", true)) {
    out.cells.push_back("not measured");
  } else if (row.contains("multimodality")) {
    std::string mm = Cell(row, "multimodality", source, method);
    if (row.value("deterministic", false)) mm += " (deterministic)";
    out.cells.push_back(mm);
  } else {
    out.cells.push_back(kDash);
  }
  return out;
}

void AppendTable(const std::vector<Table3Row>& rows, std::ostringstream* md) {
  *md << "| Method | R-Precision Top-1 ↑ | Top-2 ↑ | Top-3 ↑ | FID ↓ | "
         "MM Dist ↓ | Diversity → | MModality ↑ |\n"
         "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Table3Row& r : rows) {
    *md << "| " << r.method;
    for (const std::string& c : r.cells) *md << " | " << c;
    *md << " |\n";
  }
}

}  // namespace

std::vector<Table3Row> OurTable3Rows(const Json& metrics,
                                     const std::string& source) {
  std::vector<Table3Row> rows;
  static const char* kKnown[] = {"real", "comand", "comand_matched"};
  for (const char* key : kKnown) {
    if (metrics.contains(key))
      rows.push_back(OurRow(key, metrics[key], source));
  }
  for (const auto& [key, value] : metrics.items()) {
    if (key == "real" || key == "comand" || key == "comand_matched") continue;
    if (value.is_object() && value.contains("r_precision"))
      rows.push_back(OurRow(key, value, source));
  }
  return rows;
}

const std::vector<Table3Row>& PublishedTable3Rows() {
  // evaluation.md §9: R-precision top-1/2/3, FID, MM-Dist, Diversity,
  // MModality; ± are 95% intervals over 20 replications.
  static const std::vector<Table3Row> kRows = {
      {"Real (T2M paper)",
       {"0.511 ± 0.003",
        "0.703 ± 0.003",
        "0.797 ± 0.002",
        "0.002 ± 0.000",
        "2.974 ± 0.008",
        "9.503 ± 0.065",
        kDash}},
      {"COMAND (paper)",
       {kDash, kDash, "0.710", "1.156", kDash, "9.277", kDash}},
      {"COMAND, after matching (paper)",
       {kDash, kDash, "0.662", "0.875", kDash, "9.562", kDash}},
      {"T2M",
       {"0.455 ± 0.003",
        "0.636 ± 0.003",
        "0.736 ± 0.002",
        "1.087 ± 0.021",
        "3.347 ± 0.008",
        "9.175 ± 0.083",
        "2.219 ± 0.074"}},
      {"TM2T",
       {"0.424 ± 0.003",
        "0.618 ± 0.003",
        "0.729 ± 0.002",
        "1.501 ± 0.017",
        "3.467 ± 0.011",
        "8.589 ± 0.076",
        "2.424 ± 0.093"}},
      {"MDM (fixed evaluation)",
       {"0.418 ± 0.005",
        "0.604 ± 0.005",
        "0.707 ± 0.004",
        "0.489 ± 0.025",
        "3.630 ± 0.023",
        "9.450 ± 0.066",
        "2.870 ± 0.111"}},
      {"MotionDiffuse",
       {"0.491 ± 0.001",
        "0.681 ± 0.001",
        "0.782 ± 0.001",
        "0.630 ± 0.001",
        "3.113 ± 0.001",
        "9.410 ± 0.049",
        "1.553 ± 0.042"}},
      {"MLD",
       {"0.481 ± 0.003",
        "0.673 ± 0.003",
        "0.772 ± 0.002",
        "0.473 ± 0.013",
        "3.196 ± 0.010",
        "9.724 ± 0.082",
        "2.413 ± 0.079"}},
      {"T2M-GPT",
       {"0.491 ± 0.003",
        "0.680 ± 0.003",
        "0.775 ± 0.002",
        "0.116 ± 0.004",
        "3.118 ± 0.011",
        "9.761 ± 0.081",
        "1.856 ± 0.011"}},
      {"MoMask",
       {"0.521 ± 0.002",
        "0.713 ± 0.002",
        "0.807 ± 0.002",
        "0.045 ± 0.002",
        "2.958 ± 0.008",
        kDash,
        "1.241 ± 0.040"}},
  };
  return kRows;
}

std::string FormatTable3(const Json& metrics, const std::string& source) {
  std::ostringstream md;
  md << "# Table 3: text-to-motion\n\n";
  md << "## This run\n\n";
  if (metrics.contains("protocol")) {
    const Json& p = metrics["protocol"];
    md << "Protocol: " << metrics.value("replications", 0)
       << " replications, R-precision pool " << p.value("pool", 0)
       << " (chance "
       << "top-3 = 3/" << p.value("pool", 0) << "), " << p.value("n_items", 0)
       << " test items, " << p.value("crops_per_item", 1)
       << " crop(s) per item, diversity over " << p.value("diversity_times", 0)
       << " pairs, embedding size " << p.value("embedding_size", 0)
       << ". ± is the 95% interval over replications.\n\n";
  }
  AppendTable(OurTable3Rows(metrics, source), &md);
  md << "\n## Published (HumanML3D test set, official evaluator)\n\n"
        "Reference rows from the papers (evaluation.md §9). They are not "
        "comparable with the rows above unless those were computed on the "
        "HumanML3D test set with the official evaluator weights and pool "
        "32.\n\n";
  AppendTable(PublishedTable3Rows(), &md);
  return md.str();
}

}  // namespace comand::report
