#!/usr/bin/env python3
"""Ensemble table of the relaxation profiles (issue 9), from the run
directories of bench/relax_ensemble.sh: per profile and stress the mean, the
standard error over seeds and, against the reference profile, the difference
of the means in standard errors (z). Writes DIR/relax_ensemble.csv and
prints a Markdown table.

    python3 bench/relax_table.py DIR [--reference reference]
"""
import argparse
import csv
import json
import math
import pathlib
import re
import statistics

LOG_TIMES_S = [1e0, 1e2, 1e4, 1e6, 1e8, 1e10]


def creep_strain_at(rows, time_s):
    """Creep strain (from the end of the t = 0 cascade) at a creep time, as a step curve."""
    start = None
    for r in rows:
        if float(r["time_s"]) == 0.0:
            start = float(r["axial_strain"])
    value = 0.0
    for r in rows:
        if float(r["time_s"]) <= time_s:
            value = float(r["axial_strain"]) - start
    return value


def run_figures(run):
    summary = json.loads((run / "summary.json").read_text())
    manifest = json.loads((run / "manifest.json").read_text())
    with open(run / "creep.csv") as f:
        rows = list(csv.DictReader(f))
    steps = sum(int(r["steps"]) for r in rows[1:])
    failures = summary["failures"]["critical"] + summary["failures"]["subcritical"]
    figures = {
        "wall_s": manifest.get("wall_time_s", float("nan")),
        "failures": failures,
        "steps_per_failure": steps / max(failures, 1),
        "instantaneous_strain": summary["instantaneous_strain"],
        "creep_strain": summary["creep_strain"],
        "lambda_t": summary["lambda_t"] if summary["lambda_t"] is not None else float("nan"),
        "lambda_t_fitted": summary["lambda_t_fitted_slope"],
        "clusters_broken": summary["clusters_broken"],
        "hardin_Br": summary["psd"]["breakage"]["hardin_Br"],
    }
    relax = summary.get("relaxation", {})
    if relax.get("events"):
        figures["no_settle_share"] = relax["no_settle"] / relax["events"]
    for t in LOG_TIMES_S:
        figures[f"creep_strain_at_1e{int(math.log10(t))}s"] = creep_strain_at(rows, t)
    figures.update(stage_times(summary.get("run_time_s", {}), manifest))
    if "equilibria_at_step_cap" in summary:
        figures["equilibria_at_step_cap"] = summary["equilibria_at_step_cap"]
    if "peak_memory_bytes" in manifest:
        figures["peak_memory_MB"] = manifest["peak_memory_bytes"] / 1e6
    return figures


def stage_times(times, manifest):
    """Wall time by stage, s. `equilibration` is every settle: the loading, the
    relaxations after failures and a deposit's settle, which `preparation` also
    holds: loading_s is what remains, where a deposit less the preparation's
    time outside its settle (specimen generation), so slightly low."""
    stages = {"preparation_s": "preparation", "equilibration_s": "equilibration",
              "relaxations_s": "relaxations_after_failures"}
    out = {name: times[key] for name, key in stages.items() if key in times}
    if len(out) == len(stages):
        parameters = manifest.get("parameters", {})
        deposited = (parameters.get("sample.preparation", "deposit") == "deposit"
                     and not parameters.get("sample.specimen_in"))
        out["loading_s"] = (out["equilibration_s"] - out["relaxations_s"]
                            - (out["preparation_s"] if deposited else 0.0))
    return out


def mean_se(values):
    values = [v for v in values if not math.isnan(v)]
    if not values:
        return float("nan"), float("nan"), 0
    mean = statistics.fmean(values)
    se = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else float("nan")
    return mean, se, len(values)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("dir", type=pathlib.Path)
    parser.add_argument("--reference", default="reference")
    args = parser.parse_args()
    groups = {}
    for run in sorted(args.dir.iterdir()):
        match = re.fullmatch(r"(\w+)_s([0-9.e+-]+)_seed(\d+)", run.name)
        if not match or not (run / "summary.json").exists():
            continue
        profile, stress = match.group(1), float(match.group(2))
        groups.setdefault((stress, profile), []).append(run_figures(run))
    out_rows = []
    for (stress, profile), runs in sorted(groups.items()):
        reference = groups.get((stress, args.reference))
        for metric in runs[0]:
            mean, se, n = mean_se([r.get(metric, float("nan")) for r in runs])
            z = float("nan")
            if reference and profile != args.reference:
                ref_mean, ref_se, _ = mean_se([r.get(metric, float("nan")) for r in reference])
                spread = math.hypot(se, ref_se)
                if spread > 0:
                    z = (mean - ref_mean) / spread
            out_rows.append({"stress_Pa": stress, "profile": profile, "metric": metric,
                             "seeds": n, "mean": mean, "standard_error": se,
                             "z_vs_reference": z})
    with open(args.dir / "relax_ensemble.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(out_rows[0]))
        writer.writeheader()
        writer.writerows(out_rows)
    profiles = sorted({p for (_, p) in groups})
    for stress in sorted({s for (s, _) in groups}):
        print(f"\n### {stress / 1e6:g} MPa\n")
        print("| metric | " + " | ".join(
            f"{p} (n={len(groups.get((stress, p), []))})" for p in profiles) + " |")
        print("|---" * (len(profiles) + 1) + "|")
        present = next(p for p in profiles if (stress, p) in groups)
        metrics = [r["metric"] for r in out_rows if r["stress_Pa"] == stress
                   and r["profile"] == present]
        for metric in metrics:
            cells = []
            for p in profiles:
                row = next((r for r in out_rows if r["stress_Pa"] == stress and r["profile"] == p
                            and r["metric"] == metric), None)
                if row is None:
                    cells.append("")
                    continue
                cell = f"{row['mean']:.3g} ± {row['standard_error']:.2g}"
                if not math.isnan(row["z_vs_reference"]):
                    cell += f" (z {row['z_vs_reference']:+.1f})"
                cells.append(cell)
            print(f"| {metric} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
