#!/usr/bin/env python3
"""Per-failure relaxation cost against specimen size, from the runs of
bench/size_cost.sh: one CSV row per setting and width with the clusters,
the relaxations after failures, their iterations (mean, median: the
machine-free cost) and wall time, the loading's iterations, the preparation
time of the prepared specimen the runs shared, and the equilibrium defect
(top 1 % K_e change when the reference continues the state) where the run
probed it (numerics.defect_probe=true).

    python3 bench/size_cost.py DIR OUT.csv --note "what else ran"
    python3 bench/size_cost.py --figure OUT.csv FIGURE.png   # matplotlib: /usr/bin/python3
"""
import argparse
import csv
import json
import pathlib
import re
import statistics

COLUMNS = ["setting", "width_m", "grading", "clusters", "fragments_end", "relaxations",
           "iterations_per_relaxation_mean", "iterations_per_relaxation_median",
           "ms_per_relaxation", "ms_per_iteration", "loading_iterations", "loading_s",
           "preparation_s", "defect_top1pct_Ke_change_median_pct", "defect_failures",
           "at_cap", "started_utc"]


def rows_of(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def run_row(run, prepared):
    summary = json.loads((run / "summary.json").read_text())
    manifest = json.loads((run / "manifest.json").read_text())
    creep = rows_of(run / "creep.csv")
    steps = [int(r["steps"]) for r in creep if r["kind"] in ("critical", "subcritical")]
    loading = [int(r["steps"]) for r in creep if r["kind"] == "loading"]
    relaxations = summary["relaxation"]["events"]
    seconds = summary["run_time_s"]["relaxations_after_failures"]
    prep = json.loads((prepared / "summary.json").read_text())
    defect, defect_n = "", ""
    if (run / "defect.csv").exists():
        d = rows_of(run / "defect.csv")
        if d:
            defect = f"{100 * statistics.median(float(r['top1pct_Ke_change_median']) for r in d):.3g}"
            defect_n = len(d)
    return {
        "setting": re.sub(r"_w[0-9.]+$", "", run.name),
        "width_m": manifest["parameters"]["sample.width_m"],
        "grading": pathlib.Path(manifest["parameters"]["sample.grading_csv"]).stem,
        "clusters": summary["particles"],
        "fragments_end": creep[-1]["fragments"],
        "relaxations": relaxations,
        "iterations_per_relaxation_mean": f"{statistics.mean(steps):.4g}" if steps else "",
        "iterations_per_relaxation_median": f"{statistics.median(steps):.4g}" if steps else "",
        "ms_per_relaxation": f"{1e3 * seconds / relaxations:.4g}" if relaxations else "",
        "ms_per_iteration": f"{1e3 * seconds / sum(steps):.3g}" if steps and sum(steps) else "",
        "loading_iterations": sum(loading),
        # equilibration counts the preparation's settles too
        "loading_s": f"{max(0.0, summary['run_time_s']['equilibration'] - seconds - summary['run_time_s']['preparation']):.3g}",
        "preparation_s": f"{prep['run_time_s']['preparation']:.4g}",
        "defect_top1pct_Ke_change_median_pct": defect,
        "defect_failures": defect_n,
        "at_cap": summary["equilibria_at_step_cap"],
        "started_utc": manifest["started_utc"],
    }


def write(directory, out, note):
    runs = sorted(d for d in directory.iterdir()
                  if (d / "summary.json").exists() and not d.name.startswith("prepared_"))
    rows = []
    for run in runs:
        width = re.search(r"_w([0-9.]+)$", run.name)
        if width:
            rows.append(run_row(run, directory / f"prepared_w{width.group(1)}"))
    rows.sort(key=lambda r: (r["setting"], float(r["width_m"])))
    with open(out, "w", newline="") as f:
        f.write(f"# rockcreep per-failure relaxation cost against specimen size: "
                f"bash bench/size_cost.sh DIR SETTINGS WIDTHS EVENTS, then "
                f"python3 bench/size_cost.py DIR {out.name}; {note}\n")
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)


def figure(table, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = rows_of(table)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for setting in sorted({r["setting"] for r in rows}):
        mine = [r for r in rows if r["setting"] == setting and r["ms_per_relaxation"]]
        n = [float(r["clusters"]) for r in mine]
        for ax, key in zip(axes, ["iterations_per_relaxation_mean", "ms_per_relaxation"]):
            ax.loglog(n, [float(r[key]) for r in mine], "o-", label=setting)
    n_ref = [100, 4000]
    for ax, key, label in zip(axes, ["iterations", "ms"], ["iterations per relaxation",
                                                           "ms per relaxation (wall)"]):
        ax.set_xlabel("clusters")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    scale = [float(r["ms_per_relaxation"]) for r in rows if r["ms_per_relaxation"]]
    if scale:
        base = min(scale)
        axes[1].loglog(n_ref, [base, base * (n_ref[1] / n_ref[0]) ** 1.2], "k:",
                       label="N^1.2 (target)")
    axes[0].legend(fontsize=8)
    axes[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("source", type=pathlib.Path)
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--note", default="")
    parser.add_argument("--figure", action="store_true",
                        help="source is a CSV of this script, out the PNG")
    args = parser.parse_args()
    if args.figure:
        figure(args.source, args.out)
    else:
        write(args.source, args.out, args.note)


if __name__ == "__main__":
    main()
