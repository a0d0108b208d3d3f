#pragma once
// clang-format off
// The `report` stage (architecture.md §1): the paper's tables of this run and
// the metric gates of continuous evaluation. Reads evaluate/metrics.json,
// evaluate/multiaction.json, clusters/report.json, clusters/report.md and
// clusters/table1.md with clusters/pictures/ (and, for gates, any upstream
// stage's JSON report). Outputs in report/:
//   table3.md       Table 3: our rows, then the published rows apart
//   table1.md       Table 1: the cluster table and ablation (clusters/report.md)
//   clusters_table1.md  the clusters stage's Table 1 (clusters/table1.md:
//                   names, sizes, outliers, dominant labels, name quality)
//                   and pictures/cluster_<id>.png, the pictures it links,
//                   copied from clusters/pictures/; when clusters wrote them
//   multiaction.md  the multi-action table of evaluate/multiaction.json
//                   (stages/evaluate/multiaction_table.h), when the evaluate
//                   stage wrote one
//   report.json     {"table3": metrics.json, "clusters": {k, n_windows, label,
//                   nmi, ari, purity, nmi_verb, ablation, score, fit, quality,
//                   n_outliers, name_quality}, "multiaction":
//                   evaluate/multiaction.json, "gates": [{name, metric,
//                   value, min, max, passed, message}], "passed"}
// Each run also appends one JSON line to WORKDIR/history.jsonl (time,
// config, gate values, the rows' headline metrics) so trends can be plotted;
// the history is a log, not an output: no hash covers it.
//
// Options (config section `report`):
//   gates: FILE   a gates file (stages/report/gates.h); "" = no gates. When a
//                 gate fails, the stage fails with one line per failed gate
//                 naming the metric, the gate and the value (after writing
//                 the history line), so `comand run` exits non-zero.
// clang-format on

#include "pipeline/engine/stage.h"

namespace comand::stage::report {

// Inputs: clusters, evaluator, evaluate. Options:
// stages/report/report_options.h.
StageSpec Spec();
StageReport Run(const RunContext& context);

}  // namespace comand::stage::report
