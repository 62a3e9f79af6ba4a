#!/usr/bin/env python3
"""One table of the relaxation settings (issue 9): per setting and stress the
cost (wall time by stage, steps or iterations per failure, peak memory), the
equilibrium defect where a defect probe was run, and the ensemble z-scores
against the row's own reference, from the committed files in bench/results.
Writes bench/results/relax_summary.csv and prints it as Markdown.

    # an ensemble (bench/relax_ensemble.sh DIR ...), then commit its CSV with a '#' header
    python3 bench/relax_table.py DIR --reference reference
    # a single run directory as a CSV in relax_table's format (DIR.time: GNU time -v, optional)
    python3 bench/relax_summary.py run runs/default_1core \
        bench/results/default_200mm_one_core.csv --note "..."
    # per-failure cost against specimen size (LABEL=DIR: a run, or a folder of runs)
    python3 bench/relax_summary.py cost bench/results/relax_cost_vs_size.csv \
        small=runs/ensemble 200mm=runs/default ... --note "..."
    # the summary, then its figure (matplotlib: /usr/bin/python3)
    python3 bench/relax_summary.py
    /usr/bin/python3 bench/relax_figure.py

A row's setting is the profile's name; `source` names the file it came from
and `load` the machine load that file's header states (wall times compare
only within a load; steps and iterations are the load-free cost).
"""
import argparse
import csv
import json
import math
import pathlib
import re
import statistics
import sys

from defect_table import rows_of
from relax_table import run_figures

RESULTS = pathlib.Path(__file__).resolve().parent / "results"
MACHINE = "2-core AMD EPYC (nproc 2), Debian 12"
SMALL, FULL = "oedometer_small (60 mm)", "oedometer_creep (200 mm)"
STRAIN50 = "box2d, strain only, every 50"
# file: (its profile names -> the profiles', its reference, specimen, machine load per its header)
ENSEMBLES = {
    "relax_ensemble_small_v3.csv": (
        {"default": "box2d", "reference": "box2d_reference", "fast": "fast",
         "strain_check50": STRAIN50}, "reference", SMALL, "2-5 other jobs on the 2 cores"),
    "relax_ensemble_small_qs.csv": (
        {"qs": "default (tolerance 1e-3, float clip points)", "qs_ref": "reference (tolerance 1e-4, float clip points)"}, "qs_ref",
        SMALL, "2-4 other jobs on the 2 cores"),
    "relax_ensemble_small_default.csv": (
        {"qs": "default", "qs_ref": "reference"}, "qs_ref", SMALL,
        "one run at a time, 1-2 other jobs (no header in the file)"),
    "relax_ensemble_small_default_stresses.csv": (
        {"default": "default", "reference": "reference"}, "reference", SMALL,
        "one run at a time, a validation study on the other core"),
    "default_200mm_one_core.csv": (
        {"default": "default"}, None, FULL, "one core (taskset -c 0), quiet machine"),
}
# (setting, specimen): defect CSV and its `setting` value; one run, seed 1, 1.14 MPa
DEFECTS = {
    ("box2d", SMALL): ("defect_default_small_seed1.csv", None),
    ("admissible", SMALL): ("defect_admissible_small_seed1.csv", None),
    ("default", SMALL): ("defect_quasi_static_small_seed1.csv", None),
    ("default", FULL): ("defect_quasi_static_200mm_seed1.csv", None),
    ("fast", SMALL): ("settle_criteria_small_seed1_v3.csv", "fast (strain only, checked every 25)"),
    (STRAIN50, SMALL): ("settle_criteria_small_seed1_v3.csv", "strain only, checked every 50"),
}
DEFECT_STRESS_PA = 1.14e6
Z_METRICS = ["failures", "creep_strain", "lambda_t", "clusters_broken", "hardin_Br",
             "instantaneous_strain"]
MEAN_METRICS = ["wall_s", "preparation_s", "loading_s", "relaxations_s", "steps_per_failure",
                "failures", "equilibria_at_step_cap", "peak_memory_MB", "creep_strain",
                "lambda_t"]
COLUMNS = (["setting", "specimen", "stress_MPa", "seeds", "reference"] + MEAN_METRICS
           + ["defect_median_pct", "defect_max_pct"] + [f"z_{m}" for m in Z_METRICS]
           + ["weld_step_cost_x_compound", "weld_bond_force_rms_error_pct", "load", "source",
              "defect_source"])


def header_lines(path):
    with open(path) as f:
        return [line[1:].strip() for line in f if line.startswith("#")]


def ensemble_rows(name):
    names, reference, specimen, load = ENSEMBLES[name]
    groups = {}
    for r in rows_of(RESULTS / name):
        groups.setdefault((float(r["stress_Pa"]), r["profile"]), {})[r["metric"]] = r
    for (stress, profile), metrics in sorted(groups.items()):
        row = {"setting": names[profile], "specimen": specimen, "stress_MPa": stress / 1e6,
               "seeds": metrics["failures"]["seeds"], "load": load, "source": name,
               "reference": "(the reference)" if profile == reference
               else names.get(reference, "")}
        row.update({m: float(metrics[m]["mean"]) for m in MEAN_METRICS if m in metrics})
        if profile != reference and reference:
            row.update({f"z_{m}": float(metrics[m]["z_vs_reference"]) for m in Z_METRICS})
        yield row


def defect(row, name, setting):
    """Median over failures of the per-failure median top 1 % K_e change, %, and the worst failure's."""
    failures = [r for r in rows_of(RESULTS / name) if setting is None or r["setting"] == setting]
    changes = [100 * float(r["top1pct_Ke_change_median"]) for r in failures]
    row.update(defect_median_pct=statistics.median(changes), defect_max_pct=max(changes),
               defect_source=name + (f" ({setting})" if setting else ""))
    row.setdefault("steps_per_failure", statistics.mean(int(r["steps"]) for r in failures))


def weld_row():
    values = {}
    for r in rows_of(RESULTS / "weld_bonds.csv"):
        values.setdefault(r["metric"], []).append(float(r["value"]))
    def span(v, scale=1):
        return f"{scale * min(v):.3g}-{scale * max(v):.3g}"
    return {"setting": "box2d, weld-joint bonds", "seeds": 1, "load": "not stated in the file",
            "specimen": "one cluster (c, hex61) crushed between platens",
            "weld_step_cost_x_compound": span(values["weld_over_compound_step"]),
            "weld_bond_force_rms_error_pct": span(values["weld_vs_elastic_rms_force_error"], 100),
            "source": "weld_bonds.csv"}


def summary_rows():
    rows = []
    for name in ENSEMBLES:
        if (RESULTS / name).exists():
            rows += ensemble_rows(name)
        else:
            print(f"missing: {RESULTS / name}", file=sys.stderr)
    for (setting, specimen), (name, column) in DEFECTS.items():
        matches = [r for r in rows if (r["setting"], r["specimen"]) == (setting, specimen)
                   and r["stress_MPa"] == DEFECT_STRESS_PA / 1e6]
        if not matches:  # a setting measured by its defect probe only
            matches = [{"setting": setting, "specimen": specimen, "seeds": 1,
                        "stress_MPa": DEFECT_STRESS_PA / 1e6, "source": name,
                        "load": "not stated in the file"}]
            rows.append(matches[0])
        for row in matches:
            defect(row, name, column)
    return rows + [weld_row()]


def cell(value):
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.3g}"
    return str(value)


def write_summary():
    rows = summary_rows()
    out = RESULTS / "relax_summary.csv"
    with open(out, "w", newline="") as f:
        f.write(f"# rockcreep relaxation settings (issue 9), one row per setting and stress; "
                f"machine: {MACHINE}; each row's machine load in "
                f"`load`, its file in `source`; made by python3 bench/relax_summary.py\n"
                "# z_*: (mean - reference mean) / hypot of their standard errors, against the "
                "row's `reference` (same file and stress); defect_*: one run (seed 1, 1.14 MPa) "
                "with numerics.defect_probe, per failure the median |K_e change| of the top 1 % "
                "cracks when the yardstick continues the state: median over failures and the "
                "worst failure, %; loading_s: as bench/relax_table.py; peak memory in 1e6 bytes\n")
        writer = csv.DictWriter(f, fieldnames=COLUMNS, restval="")
        writer.writeheader()
        writer.writerows(rows)
    print_markdown(COLUMNS, rows)
    cost = RESULTS / "relax_cost_vs_size.csv"
    if cost.exists():
        cost_rows = rows_of(cost)
        print()
        print_markdown(list(cost_rows[0]), cost_rows)


def print_markdown(columns, rows):
    print("| " + " | ".join(columns) + " |")
    print("|---" * len(columns) + "|")
    for r in rows:
        cells = [f"{r[c]:+.1f}" if c.startswith("z_") and c in r and not math.isnan(r[c])
                 else cell(r.get(c, "")) for c in columns]
        print("| " + " | ".join(cells) + " |")


def time_v(path):
    """User time, s, and peak resident memory, 1e6 bytes, from GNU time -v output."""
    text = path.read_text() if path.exists() else ""
    out = {}
    if m := re.search(r"User time \(seconds\): ([\d.]+)", text):
        out["user_s"] = float(m.group(1))
    if m := re.search(r"Maximum resident set size \(kbytes\): (\d+)", text):
        out["peak_memory_MB"] = int(m.group(1)) * 1024 / 1e6
    return out


def write_run(run, out, note):
    """One run directory as rows in relax_table's format (seeds 1, no spread)."""
    manifest = json.loads((run / "manifest.json").read_text())
    figures = time_v(run.parent / f"{run.name}.time")
    figures.update(run_figures(run))
    p = manifest["parameters"]
    with open(out, "w", newline="") as f:
        f.write(f"# rockcreep run {manifest['scenario_file']} seed {manifest['seed']}, "
                f"numerics.profile={p['numerics.profile']}; "
                f"{note}; python3 bench/relax_summary.py run RUN_DIR {out}\n")
        writer = csv.writer(f)
        writer.writerow(["stress_Pa", "profile", "metric", "seeds", "mean", "standard_error",
                         "z_vs_reference"])
        for metric, value in figures.items():
            writer.writerow([p["test.stress_Pa"], p["numerics.profile"], metric, 1, value,
                             "nan", "nan"])


def relaxation_steps(run):
    """Box2D steps or iterations after the loading (creep.csv's later rows)."""
    with open(run / "creep.csv") as f:
        return sum(int(r["steps"]) for r in list(csv.DictReader(f))[1:])


def write_cost(out, sources, note):
    """Per-failure cost against specimen size: LABEL=DIR, DIR a run or a folder of runs."""
    with open(out, "w", newline="") as f:
        f.write(f"# rockcreep per-failure cost against specimen size (issue 9); machine: "
                f"{MACHINE}; {note}; python3 bench/relax_summary.py cost {out} "
                + " ".join(s.split("=", 1)[0] + "=DIR" for s in sources) + "\n")
        writer = csv.writer(f)
        writer.writerow(["specimen", "runs", "clusters", "relaxations", "ms_per_relaxation",
                         "iterations_per_relaxation", "iterations_per_failure",
                         "ms_per_iteration", "profile"])
        for label, path in (s.split("=", 1) for s in sources):
            path = pathlib.Path(path)
            runs = [path] if (path / "summary.json").exists() else sorted(
                d for d in path.iterdir() if (d / "summary.json").exists())
            summaries = [json.loads((r / "summary.json").read_text()) for r in runs]
            manifests = [json.loads((r / "manifest.json").read_text()) for r in runs]
            seconds = sum(s["run_time_s"]["relaxations_after_failures"] for s in summaries)
            relaxations = sum(s["relaxation"]["events"] for s in summaries)
            failures = sum(s["failures"]["critical"] + s["failures"]["subcritical"]
                           for s in summaries)
            iterations = sum(relaxation_steps(r) for r in runs)
            writer.writerow([label, len(runs), statistics.mean(s["particles"] for s in summaries),
                             relaxations, f"{1e3 * seconds / relaxations:.4g}",
                             f"{iterations / relaxations:.4g}", f"{iterations / failures:.4g}",
                             f"{1e3 * seconds / iterations:.3g}",
                             manifests[0]["parameters"]["numerics.profile"]])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command")
    run = sub.add_parser("run", help="one run directory as a CSV in relax_table's format")
    run.add_argument("dir", type=pathlib.Path)
    run.add_argument("out", type=pathlib.Path)
    run.add_argument("--note", default="", help="machine load and build, for the header")
    cost = sub.add_parser("cost", help="per-failure cost against specimen size")
    cost.add_argument("out", type=pathlib.Path)
    cost.add_argument("sources", nargs="+", metavar="LABEL=DIR")
    cost.add_argument("--note", default="", help="machine load and builds, for the header")
    args = parser.parse_args()
    if args.command == "run":
        write_run(args.dir, args.out, args.note)
    elif args.command == "cost":
        write_cost(args.out, args.sources, args.note)
    else:
        write_summary()


if __name__ == "__main__":
    main()
