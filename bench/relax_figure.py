#!/usr/bin/env python3
"""Run time against error of the relaxation profiles (issue 9): Box2D steps
per failure (the machine-independent cost; ensemble mean) against the
equilibrium defect (median over failures of the median relative change of
K_e of the top 1 % cracks when the reference settle continues the state,
from defect CSVs) and against the ensemble bias of lambda_t (z).

    python3 bench/relax_figure.py ENSEMBLE_CSV OUT.png PROFILE=DEFECT_CSV ...
"""
import csv
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ensemble_csv, out = sys.argv[1], sys.argv[2]
    defects = dict(arg.split("=", 1) for arg in sys.argv[3:])
    with open(ensemble_csv) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    # The stress with the most profiles measured.
    counts = {}
    for r in rows:
        if r["metric"] == "steps_per_failure":
            counts[float(r["stress_Pa"])] = counts.get(float(r["stress_Pa"]), 0) + 1
    stress = max(counts, key=lambda s: (counts[s], -s))
    def value(profile, metric, column="mean"):
        for r in rows:
            if (r["profile"], r["metric"], float(r["stress_Pa"])) == (profile, metric, stress):
                return float(r[column])
        return float("nan")
    profiles = sorted({r["profile"] for r in rows})
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    right.axhspan(-2, 2, color="0.9", zorder=0)  # within 2 standard errors
    for profile in profiles:
        steps = value(profile, "steps_per_failure")
        if profile in defects:
            with open(defects[profile]) as f:
                changes = [float(r["top1pct_Ke_change_median"]) for r in csv.DictReader(f)]
            left.scatter(steps, 100 * statistics.median(changes), s=40)
            left.annotate(profile, (steps, 100 * statistics.median(changes)))
        z = value(profile, "lambda_t", "z_vs_reference")
        right.scatter(steps, 0.0 if profile == "reference" else z, s=40)
        right.annotate(profile, (steps, 0.0 if profile == "reference" else z))
    left.set(xlabel="Box2D steps per failure", ylabel="top 1 % K_e change vs reference, %",
             title="equilibrium defect (one run, every failure)")
    right.set(xlabel="Box2D steps per failure", ylabel="lambda_t bias, z",
              title=f"ensemble bias at {stress / 1e6:g} MPa")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
