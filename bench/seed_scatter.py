#!/usr/bin/env python3
"""Seed scatter of whole creep runs by specimen: one CSV row per run (its
size, cost and creep figures) and one per specimen and figure with the mean,
the standard deviation and the coefficient of variation over its seeds; and
a figure of every run's creep curve. A LABEL=DIR argument names a folder of
finished run directories (each with manifest.json, summary.json, creep.csv).

    python3 bench/seed_scatter.py OUT.csv 200mm=runs/e200 400mm=runs/e400 --note "..."
    python3 bench/seed_scatter.py --figure FIGURE.png 200mm=runs/e200 400mm=runs/e400
        # matplotlib: /usr/bin/python3
    python3 bench/seed_scatter.py --paired OUT.csv A B
        # each figure of B less A's, seed by seed: mean +- standard error
"""
import argparse
import csv
import json
import math
import pathlib
import statistics

from size_cost import rows_of

RUN_COLUMNS = ["specimen", "seed", "width_m", "placement", "clusters", "cells",
               "preparation_porosity", "preparation_s", "wall_s", "relaxations_s",
               "world_rebuild_s", "peak_memory_MiB", "failures", "relaxations",
               "iterations_per_relaxation_mean", "iterations_per_relaxation_median", "at_cap",
               "share_of_iterations_over_2500", "ms_per_relaxation", "ms_per_iteration",
               "relaxation_ms_per_failure",
               "instantaneous_strain", "creep_strain", "lambda_t", "lambda_t_fitted_window",
               "clusters_broken", "creep_share_of_largest_five_steps"]
# The figures whose scatter over seeds is summarised.
SCATTER = ["lambda_t", "lambda_t_fitted_window", "creep_strain", "instantaneous_strain",
           "failures", "wall_s", "preparation_s", "ms_per_relaxation", "ms_per_iteration",
           "relaxation_ms_per_failure"]


def runs_in(folder):
    return sorted((p.parent for p in pathlib.Path(folder).glob("*/summary.json")),
                  key=lambda p: json.loads((p / "manifest.json").read_text())["seed"])


def run_row(label, run):
    summary = json.loads((run / "summary.json").read_text())
    manifest = json.loads((run / "manifest.json").read_text())
    if manifest["status"] != "complete":
        raise SystemExit(f"{run}: status {manifest['status']}, not a finished run")
    parameters = manifest["parameters"]
    creep = rows_of(run / "creep.csv")
    steps = [int(r["steps"]) for r in creep if r["kind"] in ("critical", "subcritical")]
    cap = int(parameters["numerics.quasi_static_max_iterations"])
    times = summary["run_time_s"]
    relaxing_s = times["relaxations_after_failures"]
    failures = summary["failures"]["critical"] + summary["failures"]["subcritical"]
    return {
        "specimen": label,
        "seed": manifest["seed"],
        "width_m": parameters["sample.width_m"],
        "placement": parameters["sample.placement"],
        "clusters": summary["particles"],
        "cells": summary["cells"],
        "preparation_porosity": f"{summary['preparation']['porosity']:.4f}",
        "preparation_s": f"{times['preparation']:.1f}",
        "wall_s": f"{manifest['wall_time_s']:.1f}",
        "relaxations_s": f"{relaxing_s:.1f}",
        "world_rebuild_s": f"{times['world_rebuild']:.1f}",
        "peak_memory_MiB": f"{manifest['peak_memory_bytes'] / 2**20:.0f}",
        "failures": failures,
        "relaxations": len(steps),
        "iterations_per_relaxation_mean": f"{statistics.mean(steps):.0f}" if steps else "",
        "iterations_per_relaxation_median": f"{statistics.median(steps):.0f}" if steps else "",
        "at_cap": sum(s >= cap for s in steps),
        # the long relaxations (jammed chips, rearrangements: docs/numerics.md)
        "share_of_iterations_over_2500": f"{sum(s for s in steps if s > 2500) / sum(steps):.2f}"
        if steps else "",
        "ms_per_relaxation": f"{1e3 * relaxing_s / len(steps):.4g}" if steps else "",
        "ms_per_iteration": f"{1e3 * relaxing_s / sum(steps):.3g}" if steps else "",
        "relaxation_ms_per_failure": f"{1e3 * relaxing_s / failures:.4g}" if failures else "",
        "instantaneous_strain": f"{summary['instantaneous_strain']:.5g}",
        "creep_strain": f"{summary['creep_strain']:.5g}",
        "lambda_t": f"{summary['lambda_t']:.4g}",
        "lambda_t_fitted_window": f"{summary['lambda_t_fitted_window']:.4g}",
        "clusters_broken": summary["clusters_broken"],
        "creep_share_of_largest_five_steps": f"{largest_steps_share(creep, 5):.2f}",
    }


def largest_steps_share(creep, count):
    """Share of the creep strain (after the t = 0 cascade) that the largest
    `count` strain increments between equilibria carry: near 1 where a few
    rearrangements make the creep, small where many failures average."""
    strain = [float(r["axial_strain"]) for r in creep]
    steps = sorted((strain[i + 1] - strain[i] for i in range(len(creep) - 1)
                    if float(creep[i + 1]["time_s"]) > 0), reverse=True)
    total = sum(steps)
    return sum(steps[:count]) / total if total > 0 else float("nan")


def scatter_rows(rows):
    out = []
    for label in dict.fromkeys(r["specimen"] for r in rows):
        mine = [r for r in rows if r["specimen"] == label]
        for name in SCATTER:
            values = [float(r[name]) for r in mine]
            mean = statistics.mean(values)
            sd = statistics.stdev(values) if len(values) > 1 else math.nan
            out.append({"specimen": label, "figure": name, "seeds": len(values),
                        "mean": f"{mean:.4g}", "sd": f"{sd:.3g}",
                        "standard_error": f"{sd / math.sqrt(len(values)):.3g}",
                        "cv": f"{sd / mean:.3g}" if mean else ""})
    return out


def write(out, groups, note):
    rows = [run_row(label, run) for label, folder in groups for run in runs_in(folder)]
    with open(out, "w", newline="") as f:
        f.write(f"# rockcreep seed scatter of whole creep runs: python3 bench/seed_scatter.py "
                f"{pathlib.Path(out).name} {' '.join(f'{l}=DIR' for l, _ in groups)}; {note}\n")
        f.write("# per run\n")
        writer = csv.DictWriter(f, fieldnames=RUN_COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    summary = pathlib.Path(out).with_name(pathlib.Path(out).stem + "_summary.csv")
    with open(summary, "w", newline="") as f:
        f.write(f"# rockcreep seed scatter by specimen, from {pathlib.Path(out).name} "
                "(sd: standard deviation over seeds; cv: sd / mean)\n")
        writer = csv.DictWriter(f, fieldnames=["specimen", "figure", "seeds", "mean", "sd",
                                               "standard_error", "cv"])
        writer.writeheader()
        writer.writerows(scatter_rows(rows))
    print(summary.read_text())


PAIRED = ["iterations_per_relaxation_mean", "iterations_per_relaxation_median", "failures",
          "relaxation_ms_per_failure", "ms_per_iteration", "world_rebuild_s",
          "instantaneous_strain", "creep_strain", "lambda_t", "clusters_broken"]


def paired(csv_path, first, second):
    """The differences of `second` from `first` over the seeds both ran: a
    paired design (the same specimen per seed), so the seed scatter of
    either setting cancels."""
    with open(csv_path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    by_seed = {label: {r["seed"]: r for r in rows if r["specimen"] == label}
               for label in (first, second)}
    seeds = sorted(set(by_seed[first]) & set(by_seed[second]), key=int)
    if len(seeds) < 2:
        raise SystemExit(f"{csv_path}: {first} and {second} share {len(seeds)} seed(s), need 2")
    print(f"{second} less {first}, seeds {' '.join(seeds)} (mean +- standard error)")
    print(f"| figure | {first} | {second} | paired difference |")
    print("| --- | --- | --- | --- |")
    for name in PAIRED:
        a = [float(by_seed[first][s][name]) for s in seeds]
        b = [float(by_seed[second][s][name]) for s in seeds]
        d = [y - x for x, y in zip(a, b)]
        error = statistics.stdev(d) / math.sqrt(len(d))
        print(f"| {name} | {statistics.mean(a):.4g} | {statistics.mean(b):.4g} | "
              f"{statistics.mean(d):+.3g} +- {error:.2g} |")


def figure(png, groups):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from report_tools import save_figure
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for colour, (label, folder) in zip(["tab:blue", "tab:red", "tab:green"], groups):
        runs = runs_in(folder)
        summaries = [json.loads((run / "summary.json").read_text()) for run in runs]
        clusters = statistics.mean(s["particles"] for s in summaries)
        for k, (run, summary) in enumerate(zip(runs, summaries)):
            creep = [r for r in rows_of(run / "creep.csv") if float(r["time_s"]) > 0]
            t = [float(r["time_s"]) for r in creep]
            e = [float(r["axial_strain"]) - summary["instantaneous_strain"] for r in creep]
            ax.step(t, e, where="post", color=colour, alpha=0.8,
                    label=f"{label}, {len(runs)} seeds (about {clusters:.0f} clusters)"
                    if k == 0 else None)
    ax.set_xscale("log")
    ax.set_xlabel("creep time t (s)")
    ax.set_ylabel("creep strain (axial strain less the instantaneous)")
    ax.set_title("Creep at 1.14 MPa, one curve per seed")
    ax.legend()
    save_figure(fig, png)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--figure", action="store_true", help="draw FIGURE.png from the runs")
    parser.add_argument("--paired", nargs=3, metavar=("CSV", "A", "B"),
                        help="paired differences of setting B from A in a written CSV")
    parser.add_argument("paths", nargs="*", help="OUT.csv (or FIGURE.png) LABEL=DIR ...")
    parser.add_argument("--note", default="", help="what else ran on the machine")
    args = parser.parse_args()
    if args.paired:
        paired(*args.paired)
        return
    files = [p for p in args.paths if "=" not in p]
    groups = [tuple(p.split("=", 1)) for p in args.paths if "=" in p]
    if not groups or len(files) != 1:
        parser.error("one output file and at least one LABEL=DIR")
    if args.figure:
        figure(files[0], groups)
    else:
        write(files[0], groups, args.note)


if __name__ == "__main__":
    main()
