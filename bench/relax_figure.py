#!/usr/bin/python3
"""Run time against error of every relaxation setting (issue 9), Box2D's and
the soft contacts', from bench/results/relax_summary.csv (bench/relax_summary.py):
steps or iterations per failure (the load-free cost) against the equilibrium
defect (median over failures of the top 1 % K_e change, %; rows with a defect
probe) and against the ensemble bias of lambda_t (z against the row's own
reference; references at 0, hollow). matplotlib is installed for the system
python only, so run it with /usr/bin/python3 (not the pyenv python3 on PATH):

    /usr/bin/python3 bench/relax_figure.py [SUMMARY_CSV [OUT.png]]
"""
import math
import pathlib
import re
import sys

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from defect_table import rows_of  # noqa: E402

RESULTS = pathlib.Path(__file__).resolve().parent / "results"


def number(row, column):
    return float(row[column]) if row.get(column) not in (None, "", "nan") else math.nan


def label(row, stress=True):
    text = row["setting"] + (f", {float(row['stress_MPa']):g} MPa" if stress else "")
    return text + (", 200 mm" if "200 mm" in row["specimen"] else "")


def main():
    summary = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else RESULTS / "relax_summary.csv"
    out = sys.argv[2] if len(sys.argv) > 2 else RESULTS / "relax_time_vs_error.png"
    header = summary.read_text().splitlines()[0]
    machine = re.search(r"machine: ([^;]+)", header).group(1)
    measured = re.search(r"measured ([^;]+)", header).group(1)
    everything = rows_of(summary)
    rows = [r for r in everything if not math.isnan(number(r, "steps_per_failure"))]
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 5.5))
    right.axhspan(-2, 2, color="0.9", zorder=0, label="|z| < 2")
    for r in rows:
        soft = r["setting"].startswith(("default", "reference"))
        color = "tab:blue" if soft else "tab:red"
        steps = number(r, "steps_per_failure")
        defect = number(r, "defect_median_pct")
        if not math.isnan(defect):
            left.scatter(steps, defect, color=color, s=30)
            left.annotate(label(r, stress=False), (steps, defect), fontsize=7, xytext=(3, 3),
                          textcoords="offset points")
        reference = r["reference"] == "(the reference)"
        z = 0.0 if reference else number(r, "z_lambda_t")
        if not math.isnan(z):
            right.scatter(steps, z, s=30, edgecolors=color,
                          facecolors="none" if reference else color)
            right.annotate(label(r), (steps, z), fontsize=7, rotation=-90 if reference else 0,
                           xytext=(-3, -6) if reference else (3, 3), textcoords="offset points",
                           va="top" if reference else "baseline")
    for axis in (left, right):
        axis.set_xscale("log")
        axis.set_xlim(0.7 * axis.get_xlim()[0], 3 * axis.get_xlim()[1])
        axis.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        axis.set_xlabel("Box2D steps (red) or FIRE iterations (blue, soft contacts) per failure")
    left.set_yscale("log")
    left.set(ylabel="top 1 % K_e change vs yardstick, median over failures, %",
             title="equilibrium defect (one run, seed 1, 1.14 MPa)")
    seeds = sorted(int(r["seeds"]) for r in rows if r["reference"])
    right.set(ylabel="lambda_t bias, z vs own reference",
              title=f"ensemble bias (oedometer_small, {seeds[0]}-{seeds[-1]} seeds)")
    low, high = right.get_ylim()
    right.set_ylim(min(low, -3), max(high, 3))
    right.legend(loc="lower right", fontsize=8)
    fig.suptitle(f"Relaxation settings, run time against error; {machine}; measured {measured}")
    weld = next(r for r in everything if "weld" in r["setting"])
    fig.text(0.01, 0.01, f"{machine}, {measured}. Wall times differ by machine load, so the "
             "cost shown is steps or iterations (relax_summary.csv: wall time by stage, `load`, "
             f"`source`). Not shown: weld-joint bonds, {weld['weld_step_cost_x_compound']} x the "
             f"compound body's cost per step, bond forces {weld['weld_bond_force_rms_error_pct']} "
             "% (RMS) off the elastic solve.", fontsize=8, wrap=True)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
