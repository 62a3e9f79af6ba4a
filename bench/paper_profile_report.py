#!/usr/bin/env python3
"""The paper's relaxation procedure and the other hypotheses for the stress
exponent against the default, from collected sweeps.

    /usr/bin/python3 bench/paper_profile_report.py SWEEP_DIR [SWEEP_DIR ...] [--doc DOC_DIR]

Each SWEEP_DIR is a sweep of bench/sweeps/paper_profile_scan_small.toml or
bench/sweeps/fidelity_hypotheses_small.toml (or any sweep whose rows vary
settings and whose [vary] is test.stress_Pa), run and collected with
`rockcreep sweep FILE --out SWEEP_DIR --collect`; a setting that an earlier
SWEEP_DIR has (the default row of both) is taken from the first. Writes into
DOC_DIR (default docs/validation): paper_profile.md, paper_profile_groups.csv,
paper_profile_fits.csv and paper_profile_lambda.png, and puts paper_profile.md
into docs/validation.md as its section 6 (scripts/validation_report.py keeps it
there when it writes the report again). Every number comes from the run
directories; the paper's Table 2 (scale 1) from data/paper_results.toml.
"""
import csv
import json
import pathlib
import sys
import tomllib

from report_tools import (ROOT, arguments, fmt, mean_se, number, read_csv, save_figure, splice_section,
                          sweep_file_names)

ARGS, DOC = arguments(sys.argv[1:])
SWEEPS = [pathlib.Path(a) for a in ARGS]
STRESSES_MPA = (0.54, 1.14, 1.94)


def paper_scale_1():
    with open(ROOT / "data" / "paper_results.toml", "rb") as f:
        fits = tomllib.load(f)["lambda_t_fit"]
    return next(f for f in fits if f["label"] == "dem_scale_1")


def setting_of(name):
    """The row's settings: the case name without the stress and the seed."""
    return name.split("_stress_Pa-")[0]


def specimen_of(sweep):
    """The scenario a sweep runs (its specimen), by file name."""
    return pathlib.Path(json.loads((sweep / "sweep.json").read_text())["scenario_file"]).stem


def label(sweep, setting):
    """A setting, named with its specimen where that is not the first sweep's."""
    own = specimen_of(sweep)
    return setting if own == specimen_of(SWEEPS[0]) else f"{own}: {setting}"


def relaxations(run_dir):
    """Cycles (or iterations), stop and residual of every relaxation after a failure."""
    rows = read_csv(run_dir / "creep.csv")
    return [(int(r["steps"]), r.get("relax_stop", ""), number(r.get("relax_residual")))
            for r in rows if r["kind"] in ("critical", "subcritical")]


def main():
    if not SWEEPS:
        sys.exit(__doc__)
    groups, sweep_of = {}, {}
    for sweep in SWEEPS:
        for c in read_csv(sweep / "sweep_cases.csv"):
            setting = label(sweep, setting_of(c["name"]))
            if c["status"] != "complete" or sweep_of.setdefault(setting, sweep) != sweep:
                continue
            c["dir"] = sweep / c["name"]
            groups.setdefault((setting, float(c["test.stress_Pa"])), []).append(c)
    settings = list(dict.fromkeys(k[0] for k in groups))
    paper = paper_scale_1()

    table = []
    for setting in settings:
        for stress in sorted(s for (name, s) in groups if name == setting):
            runs = groups[(setting, stress)]
            window = [number(c["lambda_t_fitted_window"]) or 0.0 for c in runs]
            creep = [number(c["creep_strain"]) for c in runs]
            failures = [number(c["failures"]) for c in runs]
            per_failure = [s / f for s, f in zip(creep, failures) if f]
            relax = [r for c in runs for r in relaxations(c["dir"])]
            cycles = sorted(r[0] for r in relax)
            residual = sorted(r[2] for r in relax if r[2] is not None)
            row = {
                "setting": setting,
                "stress_MPa": stress / 1e6,
                "runs": len(runs),
                "runs_without_failure": sum(1 for c in runs if not c["lambda_t"]),
                "lambda_t_window_mean": mean_se(window)[0],
                "lambda_t_window_se": mean_se(window)[1],
                "paper_lambda_t": paper["a"] * (stress / 1e6) ** paper["b"],
                "creep_strain_mean": mean_se(creep)[0],
                "creep_strain_se": mean_se(creep)[1],
                "failures_mean": mean_se(failures)[0],
                "strain_per_failure_mean": mean_se(per_failure)[0],
                "instantaneous_strain_mean": mean_se([number(c["instantaneous_strain"]) for c in runs])[0],
                "relaxations": len(relax),
                "cycles_median": cycles[len(cycles) // 2] if cycles else None,
                "stopped_at_cap": sum(1 for r in relax if r[1] == "cap"),
                "residual_median": residual[len(residual) // 2] if residual else None,
                "residual_p90": residual[int(0.9 * (len(residual) - 1))] if residual else None,
            }
            table.append(row)

    fits = []
    # Series by label; each specimen's baseline is the first series of its first sweep.
    window_fits, eq14_fits, specimen, baseline_of = {}, {}, [], {}
    for sweep in SWEEPS:
        for f in read_csv(sweep / "sweep_window_fits.csv"):
            name = label(sweep, f["series"])
            window_fits.setdefault(name, f)
            baseline_of.setdefault(specimen_of(sweep), name)
        if (sweep / "sweep_fits.csv").exists():
            for f in read_csv(sweep / "sweep_fits.csv"):
                eq14_fits.setdefault(label(sweep, f["series"]), f)
        seen = {s["series"] for s in specimen}
        specimen += [dict(s, series=label(sweep, s["series"]), specimen=specimen_of(sweep))
                     for s in read_csv(sweep / "sweep_specimen_fits.csv")
                     if label(sweep, s["series"]) not in seen]

    def b_by_seed(series):
        return {s["seed"]: number(s["b"]) for s in specimen if s["series"] == series and s["b"]}

    for series, f in window_fits.items():
        own = [s for s in specimen if s["series"] == series]
        eq14 = eq14_fits.get(series, {})
        # Paired: each specimen's b less its own b under the baseline.
        baseline = b_by_seed(baseline_of[own[0]["specimen"]]) if own else {}
        shift = [b - baseline[seed] for seed, b in b_by_seed(series).items() if seed in baseline]
        shift_mean, shift_se = mean_se(shift)
        fits.append({
            "series": series,
            "b_pooled": number(f["b"]), "b_pooled_low": number(f["b_low"]),
            "b_pooled_high": number(f["b_high"]), "a_pooled": number(f["a"]),
            "b_specimen_mean": number(own[0]["b_series_mean"]) if own else None,
            "b_specimen_sd": number(own[0]["b_series_sd"]) if own else None,
            "b_specimen_count": int(own[0]["b_series_count"]) if own else 0,
            "b_specimen_low": number(own[0]["b_series_low"]) if own else None,
            "b_specimen_high": number(own[0]["b_series_high"]) if own else None,
            "b_eq14_dropping_empty_runs": number(eq14.get("b")),
            "b_shift_from_default_mean": shift_mean, "b_shift_from_default_se": shift_se,
            "b_shift_specimens": len(shift),
            "runs": int(f["runs"]), "runs_without_failure": int(f["runs_without_failure"]),
        })

    DOC.mkdir(parents=True, exist_ok=True)
    for name, rows in (("paper_profile_groups.csv", table), ("paper_profile_fits.csv", fits)):
        with open(DOC / name, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            for r in rows:
                writer.writerow({k: ("" if v is None else f"{v:.6g}" if isinstance(v, float) else v)
                                 for k, v in r.items()})
    figure(table, paper)
    write_markdown(table, fits, paper)


def figure(table, paper):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for setting in dict.fromkeys(r["setting"] for r in table):
        rows = [r for r in table if r["setting"] == setting]
        ax.errorbar([r["stress_MPa"] for r in rows],
                    [max(r["lambda_t_window_mean"], 1e-9) for r in rows],
                    yerr=[r["lambda_t_window_se"] for r in rows], marker="o", capsize=3,
                    label=setting.replace("profile-", "").replace("_servo_max_velocity_m_per_s-", " v "))
    s = [0.5, 2.0]
    ax.plot(s, [paper["a"] * x ** paper["b"] for x in s], "k--", label="paper, Table 2 scale 1")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("stress (MPa)")
    ax.set_ylabel("lambda_t, fixed window (mean of all runs)")
    ax.legend(fontsize=7)
    save_figure(fig, DOC / "paper_profile_lambda.png", dpi=120)


def write_markdown(table, fits, paper):
    names = " and ".join(sweep_file_names(SWEEPS))
    lines = [
        "# The paper's relaxation procedure and the other hypotheses against the default",
        "",
        f"Written by `/usr/bin/python3 bench/paper_profile_report.py SWEEP_DIR ...` from sweeps of "
        f"{names}, each run with `rockcreep sweep FILE --out SWEEP_DIR --jobs 2` "
        "and `--collect`. Each seed is one specimen at every stress (its preparation does not "
        "depend on the stress), so b is also fitted per specimen. lambda_t here is the "
        "fixed-window slope (1 s to 1e10 s), which every run has: 0 where nothing crept. The "
        "hypotheses other than the relaxation (the text's K_c and K_0, contact stiffness in "
        "series, wall friction) run under the default profile.",
        "",
        f"Paper, Table 2 scale 1: lambda_t = {paper['a']:.3g} sigma^{paper['b']:.3g} (sigma in MPa; "
        "200 mm specimen, 5-40 mm).",
        "",
        "| setting | MPa | runs (no failure) | lambda_t (se) | paper | creep strain | failures | "
        "strain / failure | instantaneous | cycles / relaxation (median) | at cap | residual median (p90) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in table:
        lines.append(
            f"| {r['setting']} | {r['stress_MPa']:.2f} | {r['runs']} ({r['runs_without_failure']}) | "
            f"{fmt(r['lambda_t_window_mean'])} ({fmt(r['lambda_t_window_se'], '.2g')}) | "
            f"{fmt(r['paper_lambda_t'])} | {fmt(r['creep_strain_mean'])} | {fmt(r['failures_mean'], '.1f')} | "
            f"{fmt(r['strain_per_failure_mean'])} | {fmt(r['instantaneous_strain_mean'])} | "
            f"{fmt(r['cycles_median'], 'd')} | {r['stopped_at_cap']} of {r['relaxations']} | "
            f"{fmt(r['residual_median'], '.2g')} ({fmt(r['residual_p90'], '.2g')}) |")
    lines += [
        "",
        "Stress exponent b of lambda_t = a sigma^b: pooled (Eq. 15 on the group means, every run "
        "counted; 95 % interval from the fit), per specimen (mean, sd and 95 % t interval of the "
        "specimens' own b; a specimen with nothing crept at a stress is fitted on the others), and "
        "the Eq. 14 fit that leaves the runs without a subcritical failure out; the shift of b is "
        "paired, each specimen's b less its own under its sweeps' first setting, the default "
        "(mean +- se):",
        "",
        "| setting | b pooled [95 %] | b per specimen: mean +- sd (n) [95 %] | shift from the default | "
        "b, Eq. 14 without empty runs | runs (no failure) |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for f in fits:
        lines.append(
            f"| {f['series']} | {fmt(f['b_pooled'])} [{fmt(f['b_pooled_low'])}, {fmt(f['b_pooled_high'])}] | "
            f"{fmt(f['b_specimen_mean'])} +- {fmt(f['b_specimen_sd'])} ({f['b_specimen_count']}) "
            f"[{fmt(f['b_specimen_low'])}, {fmt(f['b_specimen_high'])}] | "
            f"{fmt(f['b_shift_from_default_mean'], '+.2f')} +- {fmt(f['b_shift_from_default_se'], '.2f')} | "
            f"{fmt(f['b_eq14_dropping_empty_runs'])} | {f['runs']} ({f['runs_without_failure']}) |")
    lines += ["", f"Paper: b = {paper['b']:.3g}.", "",
              "![lambda_t against stress](paper_profile_lambda.png)", ""]
    (DOC / "paper_profile.md").write_text("\n".join(lines))
    from report_sections import PAPER_PROFILE
    splice_section(PAPER_PROFILE, DOC)


main()
