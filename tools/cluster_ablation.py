#!/usr/bin/env python3
"""The clusters ablation (issue #15): k-means quality of each variant of the
PAE and of the clustering, as mean +- spread over several seeds.

Each (variant, seed) is one `comand run CONFIG --until clusters` with the
variant's `--set` overrides plus `pae.seed=S clusters.seed=S`, so the ingest
split stays the same for every seed and only the PAE's weights and batches
and the k-means restarts change. Runs that share the PAE settings share a
work directory (only the clusters stage reruns). Every row's figures are
read back from clusters/report.json (`quality.<set>` and `ablation[]`).

  /usr/bin/python3 tools/cluster_ablation.py                  # every variant
  /usr/bin/python3 tools/cluster_ablation.py --variants paper,default
  /usr/bin/python3 tools/cluster_ablation.py --list

Prints a progress line per run and, at the end, the markdown tables (the
ones docs/results.md carries) and writes ROOT/ablation.json with every
per-seed figure.
"""
import argparse
import hashlib
import json
import os
import statistics
import subprocess
import sys
import time

# name -> (what it changes, pae --set overrides, clusters --set overrides)
# Every run starts from the paper's settings, whatever the config's defaults
# (configs/bandai.yaml and default.yaml use the best variant); a variant's own
# overrides come after them and win.
PAPER_PAE = ["pae.input=position", "pae.hidden_channels=22",
             "pae.latent_channels=8"]
PAPER_CLUSTERS = ["clusters.features=afb", "clusters.frequency=raw",
                  "clusters.fit=all", "clusters.outliers=none"]
NO_BASELINES = ["clusters.ablation=false"]  # clusters-only variants
VARIANTS = {
    "paper": ("the paper's settings: PAE on positions (67-d), C = 8, "
              "6,000 steps; k-means on z-scored [A, F, B] of every window",
              [], PAPER_CLUSTERS),
    "log_f": ("[A, log F, B]", [],
              ["clusters.features=afb", "clusters.frequency=log"] +
              NO_BASELINES),
    "speed": ("[A, A·F, B]: each channel's frequency weighted by its "
              "amplitude", [],
              ["clusters.features=afb_speed", "clusters.frequency=raw"] +
              NO_BASELINES),
    "fit_train": ("k-means (and its z-scoring) fitted on the train split "
                  "only, the other windows assigned to the nearest centroid",
                  [], PAPER_CLUSTERS + ["clusters.fit=train"] + NO_BASELINES),
    "outliers": ("paper + 3σ outliers left out of the figures", [],
                 PAPER_CLUSTERS[:-1] + ["clusters.outliers=sigma"] +
                 NO_BASELINES),
    "speed_outliers": ("speed + 3σ outliers left out of the figures", [],
                       ["clusters.features=afb_speed",
                        "clusters.frequency=raw", "clusters.outliers=sigma"] +
                       NO_BASELINES),
    "c5": ("C = 5 (DeepPhase's latest script): 15-d latent",
           ["pae.latent_channels=5"], PAPER_CLUSTERS),
    "c16": ("C = 16: 48-d latent", ["pae.latent_channels=16"],
            PAPER_CLUSTERS),
    "c5_speed": ("C = 5 and [A, A·F, B]", ["pae.latent_channels=5"],
                 ["clusters.features=afb_speed", "clusters.frequency=raw",
                  "clusters.outliers=sigma"] + NO_BASELINES),
    "c16_speed": ("C = 16 and [A, A·F, B]", ["pae.latent_channels=16"],
                  ["clusters.features=afb_speed", "clusters.frequency=raw",
                   "clusters.outliers=sigma"] + NO_BASELINES),
    "steps_12k": ("PAE trained 12,000 steps instead of 6,000",
                  ["pae.steps=12000"], PAPER_CLUSTERS + NO_BASELINES),
    "velocity": ("PAE input: root + joint velocities (DeepPhase, 70-d)",
                 ["pae.input=velocity"], PAPER_CLUSTERS + NO_BASELINES),
    "position_velocity": ("PAE input: positions and velocities (133-d), "
                          "H = 44", ["pae.input=position_velocity",
                                     "pae.hidden_channels=44"],
                          PAPER_CLUSTERS + NO_BASELINES),
    "position_velocity_speed": ("PAE on positions and velocities, "
                                "[A, A·F, B], 3σ outliers",
                                ["pae.input=position_velocity",
                                 "pae.hidden_channels=44"],
                                ["clusters.features=afb_speed",
                                 "clusters.frequency=raw",
                                 "clusters.outliers=sigma"] + NO_BASELINES),
}
# Baselines: ablation[] rows of the runs of this variant.
BASELINES = ["pca_raw", "mean_std", "mean_std_pca", "afb_phase", "afb_speed"]


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default="configs/bandai.yaml")
    ap.add_argument("--comand", default="build/comand")
    ap.add_argument("--root", default="runs/ablation-clusters")
    ap.add_argument("--json", help="per-seed figures (ROOT/ablation.json)")
    ap.add_argument("--seeds", default="1,2,3,4,5")
    ap.add_argument("--variants", default=",".join(VARIANTS))
    ap.add_argument("--set", action="append", default=[],
                    help="extra override for every run (e.g. threads=2)")
    ap.add_argument("--until", default="clusters", choices=["latents", "clusters"],
                    help="latents: only train the PAEs (no tables)")
    ap.add_argument("--list", action="store_true", help="list the variants")
    return ap.parse_args()


def work_dir(root, config, pae_sets, extra, seed):
    key = hashlib.sha1(json.dumps([config, sorted(pae_sets), sorted(extra)])
                       .encode()).hexdigest()[:10]
    return os.path.join(root, "work", key, "seed%d" % seed)


def run_one(args, name, seed):
    _, pae_sets, cl_sets = VARIANTS[name]
    sets = (PAPER_PAE + pae_sets + PAPER_CLUSTERS + cl_sets + args.set +
            ["pae.seed=%d" % seed, "clusters.seed=%d" % seed,
             "clusters.score=test"])
    work = work_dir(args.root, args.config, pae_sets, args.set, seed)
    if args.until == "latents":
        sets = [s for s in sets if not s.startswith("clusters.")]
    cmd = [args.comand, "-q", "run", args.config, "--until", args.until,
           "--workdir", work]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("cluster_ablation: %s seed %d failed (%s):\n%s" %
                 (name, seed, " ".join(cmd), r.stderr[-3000:]))
    if args.until == "latents":
        return None, ""
    with open(os.path.join(work, "clusters", "report.json")) as f:
        report = json.load(f)
    return report, " ".join(["comand run", args.config, "--until clusters"] +
                            ["--set " + s for s in sets])


def figures(report):
    """{'<features>': {'test': {...}, 'all': {...}}} of one report."""
    out = {}
    for row in report.get("ablation", []):
        out[row["features"]] = {"test": row.get("test", row),
                                "all": row.get("all", {})}
    q = report.get("quality", {})
    out["configured"] = {"test": q.get("test", {}), "all": q.get("all", {}),
                         "test_inliers": q.get("test_inliers", {})}
    out["name_quality"] = report.get("name_quality")
    return out


def stat(values):
    values = [v for v in values if v is not None]
    if not values:
        return "—"
    m = statistics.mean(values)
    s = statistics.stdev(values) if len(values) > 1 else 0.0
    return "%.3f ± %.3f" % (m, s)


def table(results, names, key, label_set):
    rows = ["| variant | %s NMI | %s ARI | %s NMI, inliers | all-window NMI "
            "| name quality |" % (label_set, label_set, label_set),
            "| --- | --- | --- | --- | --- | --- |"]
    for name in names:
        per_seed = results[name]["seeds"]
        col = lambda m, s: stat([r[key][s].get(m) for r in per_seed])
        nq = stat([r["name_quality"] for r in per_seed])
        inl = stat([r[key].get(label_set + "_inliers", {}).get("nmi")
                    for r in per_seed])
        rows.append("| %s | %s | %s | %s | %s | %s |" % (
            name, col("nmi", label_set), col("ari", label_set), inl,
            col("nmi", "all"), nq))
    return "\n".join(rows)


def main():
    args = parse_args()
    if args.list:
        for name, (doc, p, c) in VARIANTS.items():
            print("%-18s %s\n%18s %s" % (name, doc, "", " ".join(p + c)))
        return
    seeds = [int(s) for s in args.seeds.split(",")]
    names = [n for n in args.variants.split(",") if n]
    for n in names:
        if n not in VARIANTS:
            sys.exit("cluster_ablation: unknown variant '%s' (--list)" % n)
    results, start, done = {}, time.time(), 0
    total = len(names) * len(seeds)
    for name in names:
        results[name] = {"doc": VARIANTS[name][0], "seeds": []}
        for seed in seeds:
            report, command = run_one(args, name, seed)
            done += 1
            el = time.time() - start
            if report is None:
                print("[%d/%d] %s seed %d: latents (%.0f s, %.0f s left)" %
                      (done, total, name, seed, el, el / done * (total - done)),
                      flush=True)
                continue
            f = figures(report)
            results[name]["seeds"].append(f)
            results[name]["command"] = command.replace(
                "pae.seed=%d" % seed, "pae.seed=S").replace(
                "clusters.seed=%d" % seed, "clusters.seed=S")
            print("[%d/%d] %s seed %d: test NMI %.3f ARI %.3f  (%.0f s, "
                  "%.0f s left)" % (done, total, name, seed,
                                    f["configured"]["test"].get("nmi", 0),
                                    f["configured"]["test"].get("ari", 0),
                                    el, el / done * (total - done)),
                  flush=True)
    if args.until == "latents":
        print("cluster_ablation: %d PAE runs in %.0f s" % (total, time.time() - start))
        return
    os.makedirs(args.root, exist_ok=True)
    json_path = args.json or os.path.join(args.root, "ablation.json")
    with open(json_path, "w") as f:
        json.dump({"config": args.config, "seeds": seeds,
                   "results": results}, f, indent=1)
    print("\n## Variants (configured features; mean ± sample std over "
          "seeds %s)\n" % args.seeds)
    print(table(results, names, "configured", "test"))
    base, base_names = {}, []
    for name in names:
        for b in BASELINES:
            per = [{"configured": r[b], "name_quality": None}
                   for r in results[name]["seeds"] if b in r]
            if per:
                label = "%s (%s, %d-d)" % (b, name, per[0]["configured"]
                                           ["test"].get("dims", 0))
                base[label] = {"seeds": per}
                base_names.append(label)
    if base:
        print("\n## Baselines (k-means on the same windows, seeds %s)\n"
              % args.seeds)
        print(table(base, base_names, "configured", "test"))
    print("\n## Commands\n")
    for name in names:
        print("- `%s`: %s; `%s`" % (name, results[name]["doc"],
                                    results[name]["command"]))
    print("\ncluster_ablation: %d runs in %.0f s; per-seed figures in %s"
          % (total, time.time() - start, json_path))


if __name__ == "__main__":
    main()
