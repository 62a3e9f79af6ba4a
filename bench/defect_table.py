#!/usr/bin/env python3
"""Equilibrium defect per setting (issue 9), from defect rows: a defect.csv of
a run with numerics.defect_probe=true, or a combined file with `setting` and
`yardstick` columns (bench/results/settle_criteria_small_seed1.csv). Prints a
Markdown table: steps per failure (the cost), the median over failures of the
median relative change of the top 1 % K_e when the yardstick settle continues
the state, the share of failures above 1 %, and the change of the next
failure's life in decades.

    python3 bench/defect_table.py FILE [FILE ...]
"""
import csv
import statistics
import sys


def rows_of(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def summary(rows):
    median_change = [float(r["top1pct_Ke_change_median"]) for r in rows]
    life = sorted(abs(float(r["next_life_change_decades"])) for r in rows
                  if r["next_life_change_decades"] not in ("", "nan"))
    steps = [int(r["steps"]) for r in rows]
    return (len(rows), statistics.mean(steps), statistics.median(steps),
            100 * statistics.median(median_change), 100 * statistics.mean(median_change),
            100 * sum(c > 0.01 for c in median_change) / len(rows),
            statistics.median(life) if life else float("nan"),
            life[int(0.9 * (len(life) - 1))] if life else float("nan"))


def main():
    print("| setting | yardstick | failures | steps / failure, mean (median) | top 1 % K_e "
          "change, median (mean) % | failures over 1 % | next life, median / p90 decades |")
    print("|---|---|---|---|---|---|---|")
    for path in sys.argv[1:]:
        rows = rows_of(path)
        groups = {}
        for r in rows:
            key = (r.get("setting", path), r.get("yardstick", "reference"))
            groups.setdefault(key, []).append(r)
        for (setting, yardstick), group in groups.items():
            n, mean, med, ke, ke_mean, over, life, life90 = summary(group)
            print(f"| {setting} | {yardstick} | {n} | {mean:.0f} ({med:.0f}) | {ke:.2f} "
                  f"({ke_mean:.1f}) | {over:.0f} % | {life:.3f} / {life90:.2f} |")


if __name__ == "__main__":
    main()
