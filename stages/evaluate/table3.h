#pragma once
// Table 3 of the paper (HumanML3D text-to-motion) in Markdown: our rows from
// evaluate/metrics.json (architecture.md §4) and, in a separate table, the
// published numbers of evaluation.md §9. The two are never mixed: ours come
// from this run's evaluator and data, the published ones from the official
// evaluator on the HumanML3D test set.

#include <string>
#include <vector>

#include "pipeline/core/json_io.h"

namespace comand::report {

// One row of the table as printed: metric cells already formatted.
struct Table3Row {
  std::string method;
  // top-1, top-2, top-3, FID, MM-Dist, Diversity, MModality ("–" if absent)
  std::vector<std::string> cells;
};

// Rows of `metrics` (the evaluate/metrics.json object) in the order real,
// comand, comand_matched, then any other method key in sorted order. Each
// value is printed as "mean ± ci" with 3 decimals. Throws InputError naming
// `source` when a present row lacks a metric.
std::vector<Table3Row> OurTable3Rows(const Json& metrics,
                                     const std::string& source);

// The published HumanML3D rows of evaluation.md §9 (official evaluator).
const std::vector<Table3Row>& PublishedTable3Rows();

// The Markdown: a heading, the protocol line (pool, n_items, embedding
// size, replications), our table, then the published table under its own
// heading with its caveat.
std::string FormatTable3(const Json& metrics, const std::string& source);

}  // namespace comand::report
