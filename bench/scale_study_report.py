#!/usr/bin/env python3
"""The paper's scale study (Sect. 6: Table 2, Eq. 16, Figs. 21-24) from collected sweeps.

    /usr/bin/python3 bench/scale_study_report.py SWEEP_DIR [SWEEP_DIR ...] [--doc DOC_DIR]

Each SWEEP_DIR is a sweep of scenarios/scale_study_small.toml (or any sweep
that varies sample.scale and test.stress_Pa over scaled copies), run and
collected with `rockcreep sweep FILE --out SWEEP_DIR --collect`; its profile
(its [set] but sample.scaled_copy and the outputs, else "default") labels it. Writes into DOC_DIR
(default docs/validation): scale_study.md, scale_study_groups.csv,
scale_study_table2.csv, scale_study_eq16.csv and the figures
scale_study_fig21-24.png, and puts scale_study.md into docs/validation.md as
its section 7. Every number comes from the run directories; the paper's
Table 2 and Eq. 16 from data/paper_results.toml.

lambda_t is the fixed-window slope of every run (0 where nothing crept). Table
2 is fitted two ways: pooled, Eq. 15 on the seed means of each stress (the
paper's form: one curve per scale), and per specimen, each seed's own a and b
(a seed is one specimen at every scale and stress), whose spread gives the
intervals.
"""
import json
import math
import pathlib
import statistics
import sys
import tomllib

from report_tools import (ROOT, arguments, fmt, mean_se, number, read_csv, save_figure, splice_section,
                          sweep_file_names, t975, write_csv)

ARGS, DOC = arguments(sys.argv[1:])
SWEEPS = [pathlib.Path(a) for a in ARGS]
FIG21_STRESS_MPA = 1.14
PAPER_D_MAX_MM = 40.0  # the paper's sample 1 (5-40 mm) at scale 1

def line_fit(x, y):
    """Least squares y = k + m x: m, k, their 95 % half-widths and R^2 (None below 2 points)."""
    n = len(x)
    if n < 2 or len(set(x)) < 2:
        return None
    mx, my = statistics.mean(x), statistics.mean(y)
    sxx = sum((a - mx) ** 2 for a in x)
    m = sum((a - mx) * (b - my) for a, b in zip(x, y)) / sxx
    k = my - m * mx
    ss_res = sum((b - k - m * a) ** 2 for a, b in zip(x, y))
    ss_tot = sum((b - my) ** 2 for b in y)
    r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else 1.0
    if n > 2:
        s2 = ss_res / (n - 2)
        t = t975(n - 2)
        dm = t * math.sqrt(s2 / sxx)
        dk = t * math.sqrt(s2 * (1.0 / n + mx * mx / sxx))
    else:
        dm = dk = math.nan
    return {"m": m, "k": k, "dm": dm, "dk": dk, "r2": r2, "n": n}


def stress_law(stress_mpa, lam):
    """Eq. 15, lambda_t = a sigma^b, on the points with lambda_t > 0."""
    pts = [(math.log(s), math.log(v)) for s, v in zip(stress_mpa, lam) if v and v > 0]
    f = line_fit([p[0] for p in pts], [p[1] for p in pts])
    if not f:
        return None
    return {"a": math.exp(f["k"]), "a_low": math.exp(f["k"] - f["dk"]),
            "a_high": math.exp(f["k"] + f["dk"]), "b": f["m"], "b_low": f["m"] - f["dm"],
            "b_high": f["m"] + f["dm"], "r2": f["r2"], "points": f["n"]}


def t_interval(values):
    m, se = mean_se(values)
    if m is None:
        return None, None, None, None
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    half = t975(len(values) - 1) * se if len(values) > 1 else math.nan
    return m, sd, m - half, m + half


def paper_values():
    with open(ROOT / "data" / "paper_results.toml", "rb") as f:
        data = tomllib.load(f)
    fits = {f["label"]: f for f in data["lambda_t_fit"]}
    law = next(l for l in data["lambda_t_size_law"] if l["label"] == "eq16")
    return fits, law


def profile_of(sweep):
    """A sweep's label: its [set] but the scale study's own keys, "default" if nothing else."""
    index = json.loads((sweep / "sweep.json").read_text())
    own = {"sample.scaled_copy", "output.vtk", "output.tables"}
    def shown(value):
        try:
            return f"{float(value):g}"
        except ValueError:
            return value.strip('"')

    settings = [f"{key.split('.', 1)[-1]}={shown(value)}"
                for key, value in index.get("set", {}).items() if key not in own]
    return ", ".join(settings) or "default"


def load_cases():
    cases = []
    for sweep in SWEEPS:
        profile = profile_of(sweep)
        for c in read_csv(sweep / "sweep_cases.csv"):
            if c["status"] != "complete":
                continue
            summary = json.loads((sweep / c["name"] / "summary.json").read_text())
            cases.append({
                "profile": profile, "dir": sweep / c["name"], "seed": int(c["seed"]),
                "scale": float(c["sample.scale"]), "stress_MPa": float(c["test.stress_Pa"]) / 1e6,
                "lambda": number(c["lambda_t_fitted_window"]) or 0.0,
                "crept": c["lambda_t"] != "",
                "creep_strain": number(c["creep_strain"]),
                "instantaneous_strain": number(c["instantaneous_strain"]),
                "failures": number(c["failures"]),
                "sub_clusters": number(c["fragments"]) - number(c["particles"]),
                "clusters_broken": number(c["clusters_broken"]),
                "porosity": number(c["preparation_porosity"]),
                "wall_s": number(c["wall_time_s"]),
                "d_max_mm": 1e3 * summary["grading_max_size_m"],
            })
    return cases


def keys(cases, *names):
    return sorted({tuple(c[n] for n in names) for c in cases})


def group_table(cases):
    rows = []
    for profile, scale, stress in keys(cases, "profile", "scale", "stress_MPa"):
        g = [c for c in cases if (c["profile"], c["scale"], c["stress_MPa"]) == (profile, scale, stress)]
        row = {"profile": profile, "scale": scale, "d_max_mm": g[0]["d_max_mm"], "stress_MPa": stress,
               "runs": len(g), "runs_without_failure": sum(1 for c in g if not c["crept"])}
        for name in ("lambda", "creep_strain", "instantaneous_strain", "failures", "sub_clusters",
                     "porosity", "wall_s"):
            m, se = mean_se([c[name] for c in g])
            row[name + "_mean"], row[name + "_se"] = m, se
        row["wall_s_total"] = sum(c["wall_s"] for c in g)
        rows.append(row)
    return rows


def table2(cases, groups, paper_fits):
    rows = []
    for profile, scale in keys(cases, "profile", "scale"):
        g = [r for r in groups if (r["profile"], r["scale"]) == (profile, scale)]
        pooled = stress_law([r["stress_MPa"] for r in g], [r["lambda_mean"] for r in g]) or {}
        own = []
        for (seed,) in keys([c for c in cases if (c["profile"], c["scale"]) == (profile, scale)], "seed"):
            s = [c for c in cases if (c["profile"], c["scale"], c["seed"]) == (profile, scale, seed)]
            fit = stress_law([c["stress_MPa"] for c in s], [c["lambda"] for c in s])
            if fit:
                own.append(fit)
        b_mean, b_sd, b_low, b_high = t_interval([f["b"] for f in own])
        lna_mean, lna_sd, lna_low, lna_high = t_interval([math.log(f["a"]) for f in own])
        paper = paper_fits.get(f"dem_scale_{scale:g}", {})
        rows.append({
            "profile": profile, "scale": scale, "d_max_mm": g[0]["d_max_mm"],
            "stresses": len(g), "runs": sum(r["runs"] for r in g),
            "runs_without_failure": sum(r["runs_without_failure"] for r in g),
            "a_pooled": pooled.get("a"), "a_pooled_low": pooled.get("a_low"),
            "a_pooled_high": pooled.get("a_high"), "b_pooled": pooled.get("b"),
            "b_pooled_low": pooled.get("b_low"), "b_pooled_high": pooled.get("b_high"),
            "r2_pooled": pooled.get("r2"), "specimens": len(own),
            "a_specimen_geomean": math.exp(lna_mean) if lna_mean is not None else None,
            "a_specimen_low": math.exp(lna_low) if own and len(own) > 1 else None,
            "a_specimen_high": math.exp(lna_high) if own and len(own) > 1 else None,
            "b_specimen_mean": b_mean, "b_specimen_sd": b_sd,
            "b_specimen_low": b_low if len(own) > 1 else None,
            "b_specimen_high": b_high if len(own) > 1 else None,
            "paper_d_max_mm": PAPER_D_MAX_MM * scale, "paper_a": paper.get("a"),
            "paper_b": paper.get("b"), "paper_r2": paper.get("r2"),
        })
    return rows


def size_law(d_max_mm, a, b):
    """Eq. 16: a = c d^e, b = m ln d + k (d in mm)."""
    pts = [(d, x, y) for d, x, y in zip(d_max_mm, a, b) if x and x > 0 and y is not None]
    fa = line_fit([math.log(p[0]) for p in pts], [math.log(p[1]) for p in pts])
    fb = line_fit([math.log(p[0]) for p in pts], [p[2] for p in pts])
    if not fa or not fb:
        return None
    return {"c": math.exp(fa["k"]), "c_low": math.exp(fa["k"] - fa["dk"]),
            "c_high": math.exp(fa["k"] + fa["dk"]), "e": fa["m"], "e_low": fa["m"] - fa["dm"],
            "e_high": fa["m"] + fa["dm"], "m": fb["m"], "m_low": fb["m"] - fb["dm"],
            "m_high": fb["m"] + fb["dm"], "k": fb["k"], "k_low": fb["k"] - fb["dk"],
            "k_high": fb["k"] + fb["dk"], "scales": fa["n"]}


def eq16(cases, t2, law):
    rows = []
    for (profile,) in keys(cases, "profile"):
        rows_p = [r for r in t2 if r["profile"] == profile]
        pooled = size_law([r["d_max_mm"] for r in rows_p], [r["a_pooled"] for r in rows_p],
                          [r["b_pooled"] for r in rows_p])
        if pooled:
            rows.append({"profile": profile, "fit": "pooled", **pooled})
        per_seed = []
        for (seed,) in keys([c for c in cases if c["profile"] == profile], "seed"):
            d, a, b = [], [], []
            for (scale,) in keys([c for c in cases if c["profile"] == profile], "scale"):
                s = [c for c in cases if (c["profile"], c["scale"], c["seed"]) == (profile, scale, seed)]
                fit = stress_law([c["stress_MPa"] for c in s], [c["lambda"] for c in s]) if s else None
                if fit:
                    d.append(s[0]["d_max_mm"])
                    a.append(fit["a"])
                    b.append(fit["b"])
            f = size_law(d, a, b)
            if f:
                per_seed.append(f)
        if len(per_seed) > 1:
            row = {"profile": profile, "fit": f"per specimen ({len(per_seed)})", "scales": None}
            for name in ("c", "e", "m", "k"):
                values = [f[name] if name != "c" else math.log(f["c"]) for f in per_seed]
                mean, _, low, high = t_interval(values)
                if name == "c":
                    mean, low, high = math.exp(mean), math.exp(low), math.exp(high)
                row[name], row[name + "_low"], row[name + "_high"] = mean, low, high
            rows.append(row)
    rows.append({"profile": "paper", "fit": "Eq. 16", "c": law["a_coefficient"], "e": law["a_exponent"],
                 "m": law["b_slope"], "k": law["b_intercept"], "scales": 5})
    return rows


def strain_curve(run_dir, times):
    """Axial strain at each time (the last equilibrium at or before it)."""
    rows = read_csv(run_dir / "creep.csv")
    out, at = [], 0
    for t in times:
        while at + 1 < len(rows) and float(rows[at + 1]["time_s"]) <= t:
            at += 1
        out.append(float(rows[at]["axial_strain"]))
    return out


def psd(run_dir, which):
    rows = read_csv(run_dir / f"psd_{which}.csv")
    return [float(r["size_m"]) for r in rows], [float(r["percent_passing"]) for r in rows]


def figures(cases, groups, t2, e16, law, paper_fits):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    profiles = [p for (p,) in keys(cases, "profile")]
    scales = [s for (s,) in keys(cases, "scale")]
    colours = plt.cm.viridis([i / max(1, len(scales) - 1) for i in range(len(scales))])

    # Fig. 21: strain against log time at 1.14 MPa, the seed range shaded.
    times = [10 ** (x / 10) for x in range(-30, 101)]
    fig, axes = plt.subplots(1, len(profiles), figsize=(6.5 * len(profiles), 4.5), squeeze=False)
    for ax, profile in zip(axes[0], profiles):
        for scale, colour in zip(scales, colours):
            runs = [c for c in cases if (c["profile"], c["scale"]) == (profile, scale)
                    and abs(c["stress_MPa"] - FIG21_STRESS_MPA) < 1e-9]
            if not runs:
                continue
            curves = [strain_curve(c["dir"], times) for c in runs]
            mean = [statistics.mean(v) for v in zip(*curves)]
            ax.fill_between(times, [min(v) for v in zip(*curves)], [max(v) for v in zip(*curves)],
                            color=colour, alpha=0.2)
            ax.plot(times, mean, color=colour, label=f"scale {scale:g} ({len(runs)} seeds)")
        ax.set_xscale("log")
        ax.set_xlabel("creep time (s)")
        ax.set_ylabel("axial strain")
        ax.set_title(f"{profile}: {FIG21_STRESS_MPA} MPa, mean and seed range")
        ax.legend(fontsize=7)
    save_figure(fig, DOC / "scale_study_fig21.png")

    # Fig. 22: sub-clusters per scale, and grading before and after / d_max (seed 1).
    fig, (ax_n, ax_g) = plt.subplots(1, 2, figsize=(12, 4.5))
    for profile, marker in zip(profiles, "os^"):
        rows = [r for r in groups if r["profile"] == profile and abs(r["stress_MPa"] - FIG21_STRESS_MPA) < 1e-9]
        ax_n.errorbar([r["scale"] for r in rows], [r["sub_clusters_mean"] for r in rows],
                      yerr=[r["sub_clusters_se"] for r in rows], marker=marker, capsize=3, label=profile)
    ax_n.set_xscale("log")
    ax_n.set_xlabel("scale")
    ax_n.set_ylabel(f"sub-clusters made by breakage at {FIG21_STRESS_MPA} MPa (mean +- se)")
    ax_n.legend(fontsize=7)
    shown_seed = None
    for scale, colour in zip(scales, colours):
        runs = [c for c in cases if c["profile"] == profiles[0] and c["scale"] == scale
                and abs(c["stress_MPa"] - FIG21_STRESS_MPA) < 1e-9]
        if not runs:
            continue
        run = min(runs, key=lambda c: c["seed"])
        shown_seed = run["seed"]
        for which, style in (("initial", ":"), ("final", "-")):
            size, passing = psd(run["dir"], which)
            ax_g.plot([s * 1e3 / run["d_max_mm"] for s in size], passing, style, color=colour,
                      label=f"scale {scale:g} {which}")
    ax_g.set_xscale("log")
    ax_g.set_xlabel("size / d_max")
    ax_g.set_ylabel("percent passing")
    ax_g.set_title(f"{profiles[0]}, {FIG21_STRESS_MPA} MPa, seed {shown_seed}")
    ax_g.legend(fontsize=6, ncol=2)
    save_figure(fig, DOC / "scale_study_fig22.png")

    # Fig. 23: lambda_t against stress per scale, the pooled Eq. 15 fits; the paper's dashed.
    fig, axes = plt.subplots(1, len(profiles), figsize=(6.5 * len(profiles), 4.5), squeeze=False)
    s_line = [0.5, 2.0]
    for ax, profile in zip(axes[0], profiles):
        for scale, colour in zip(scales, colours):
            rows = [r for r in groups if (r["profile"], r["scale"]) == (profile, scale)]
            ax.errorbar([r["stress_MPa"] for r in rows], [max(r["lambda_mean"], 1e-8) for r in rows],
                        yerr=[r["lambda_se"] for r in rows], fmt="o", color=colour, capsize=2,
                        label=f"scale {scale:g}")
            fit = next((r for r in t2 if (r["profile"], r["scale"]) == (profile, scale)), None)
            if fit and fit["a_pooled"]:
                ax.plot(s_line, [fit["a_pooled"] * s ** fit["b_pooled"] for s in s_line], color=colour)
            paper = paper_fits.get(f"dem_scale_{scale:g}")
            if paper:
                ax.plot(s_line, [paper["a"] * s ** paper["b"] for s in s_line], "--", color=colour, lw=0.8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("stress (MPa)")
        ax.set_ylabel("lambda_t (fixed window, mean of seeds)")
        ax.set_title(f"{profile}: Eq. 15 fits; dashed: paper, Table 2")
        ax.legend(fontsize=7)
    save_figure(fig, DOC / "scale_study_fig23.png")

    # Fig. 24: lambda_t of the refitted Eq. 16 (and of the paper's) against the simulated.
    fig, axes = plt.subplots(1, len(profiles), figsize=(6.5 * len(profiles), 4.5), squeeze=False)
    for ax, profile in zip(axes[0], profiles):
        fit = next((r for r in e16 if r["profile"] == profile and r["fit"] == "pooled"), None)
        rows = [r for r in groups if r["profile"] == profile and r["lambda_mean"] > 0]
        sim = [r["lambda_mean"] for r in rows]
        if fit:
            ours = [fit["c"] * r["d_max_mm"] ** fit["e"] *
                    r["stress_MPa"] ** (fit["m"] * math.log(r["d_max_mm"]) + fit["k"]) for r in rows]
            ax.loglog(sim, ours, "o", label="refitted Eq. 16 at our d_max")
        theirs = [law["a_coefficient"] * r["d_max_mm"] ** law["a_exponent"] *
                  r["stress_MPa"] ** (law["b_slope"] * math.log(r["d_max_mm"]) + law["b_intercept"])
                  for r in rows]
        ax.loglog(sim, theirs, "x", label="paper's Eq. 16 at our d_max")
        lo, hi = min(sim + theirs) / 2, max(sim + theirs) * 2
        ax.loglog([lo, hi], [lo, hi], "k-", lw=0.8)
        ax.set_xlabel("simulated lambda_t (mean of seeds)")
        ax.set_ylabel("lambda_t of Eq. 16")
        ax.set_title(profile)
        ax.legend(fontsize=7)
    save_figure(fig, DOC / "scale_study_fig24.png")


def write_markdown(cases, groups, t2, e16):
    names = ", ".join(sweep_file_names(SWEEPS))
    lines = [
        "# The scale study (the paper's Sect. 6)",
        "",
        f"Written by `/usr/bin/python3 bench/scale_study_report.py SWEEP_DIR ...` from sweeps of {names}, "
        "each run with `rockcreep sweep FILE --out SWEEP_DIR --jobs 2` and `--collect`. Each seed's "
        "specimen (`oedometer_small`, 60 mm, 5-10 mm at scale 1) is prepared once at scale 1 and "
        "copied exactly at every scale (`sample.scaled_copy`): positions, cells and cracks times the "
        "scale, crack.A and crack.s unchanged, as the paper scales its sample 1. lambda_t is the "
        "fixed-window slope (1 s to 1e10 s) that every run has, 0 where nothing crept.",
        "",
        "## Table 2: lambda_t = a sigma^b per scale (sigma in MPa)",
        "",
        "Pooled: Eq. 15 on the seed means of each stress, 95 % intervals from the fit (the paper's form, "
        "one curve per scale). Per specimen: each seed's own fit; b is the mean +- sd of those with "
        "its 95 % t interval, a their geometric mean with its interval. The paper's sample 1 is "
        "200 mm, 5-40 mm: its d_max is 4 times ours at every scale.",
        "",
        "| setting | scale | d_max mm (paper) | runs (no failure) | a pooled [95 %] | b pooled [95 %] | R^2 | "
        "a per specimen [95 %] | b per specimen: mean +- sd [95 %] | paper a | paper b | paper R^2 |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in t2:
        lines.append(
            f"| {r['profile']} | {r['scale']:g} | {r['d_max_mm']:.0f} ({r['paper_d_max_mm']:.0f}) | "
            f"{r['runs']} ({r['runs_without_failure']}) | {fmt(r['a_pooled'])} [{fmt(r['a_pooled_low'])}, "
            f"{fmt(r['a_pooled_high'])}] | {fmt(r['b_pooled'])} [{fmt(r['b_pooled_low'])}, "
            f"{fmt(r['b_pooled_high'])}] | {fmt(r['r2_pooled'], '.2f')} | {fmt(r['a_specimen_geomean'])} "
            f"[{fmt(r['a_specimen_low'])}, {fmt(r['a_specimen_high'])}] | {fmt(r['b_specimen_mean'])} +- "
            f"{fmt(r['b_specimen_sd'])} [{fmt(r['b_specimen_low'])}, {fmt(r['b_specimen_high'])}] | "
            f"{fmt(r['paper_a'])} | {fmt(r['paper_b'])} | {fmt(r['paper_r2'], '.2f')} |")
    paper_fits, _ = paper_values()
    lines += ["", "Ortega's oedometer tests (the paper's Table 2): " + "; ".join(
        f"{label.replace('ortega_', '').replace('_', '-')}: a {f['a']:.3g}, b {f['b']:.3g}, R^2 {f['r2']:.2f}"
        for label, f in paper_fits.items() if label.startswith("ortega")) + ".", "",
        "## Eq. 16: a = c d_max^e, b = m ln(d_max) + k (d_max in mm)", "",
        "Fitted across the scales on the pooled a and b (95 % intervals from the fit), and per "
        "specimen (each seed's own Eq. 16; mean and 95 % t interval over seeds). e and m do not "
        "depend on the unit or on the specimen's d_max at scale 1, so they compare with the paper's "
        "directly; c and k do not (our d_max is a quarter of the paper's).", "",
        "| setting | fit | c [95 %] | e [95 %] | m [95 %] | k [95 %] |", "| --- | --- | --- | --- | --- | --- |"]
    for r in e16:
        def iv(name, spec=".3g"):
            low, high = r.get(name + "_low"), r.get(name + "_high")
            return fmt(r[name], spec) + ("" if low is None else f" [{fmt(low, spec)}, {fmt(high, spec)}]")
        lines.append(f"| {r['profile']} | {r['fit']} | {iv('c')} | {iv('e')} | {iv('m')} | {iv('k')} |")
    lines += ["", "## Groups: every scale and stress", "",
              "| setting | scale | MPa | runs (no failure) | lambda_t (se) | creep strain (se) | "
              "instantaneous strain | failures | sub-clusters | preparation porosity | wall s per run |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in groups:
        lines.append(
            f"| {r['profile']} | {r['scale']:g} | {r['stress_MPa']:.2f} | {r['runs']} ({r['runs_without_failure']}) | "
            f"{fmt(r['lambda_mean'])} ({fmt(r['lambda_se'], '.2g')}) | {fmt(r['creep_strain_mean'])} "
            f"({fmt(r['creep_strain_se'], '.2g')}) | {fmt(r['instantaneous_strain_mean'], '.4f')} | "
            f"{fmt(r['failures_mean'], '.0f')} | {fmt(r['sub_clusters_mean'], '.0f')} | "
            f"{fmt(r['porosity_mean'], '.4f')} | {fmt(r['wall_s_mean'], '.0f')} |")
    lines += ["", "## Cost", ""]
    for (profile,) in keys(cases, "profile"):
        p = [c for c in cases if c["profile"] == profile]
        lines.append(f"- {profile}: {len(p)} runs, {sum(c['wall_s'] for c in p) / 3600:.2f} h of run wall "
                     f"time (one core per run); by scale: " + ", ".join(
                         f"{s:g}: {sum(c['wall_s'] for c in p if c['scale'] == s):.0f} s"
                         for (s,) in keys(p, "scale")) + ".")
    lines += ["", "![Fig. 21](scale_study_fig21.png)", "", "![Fig. 22](scale_study_fig22.png)", "",
              "![Fig. 23](scale_study_fig23.png)", "", "![Fig. 24](scale_study_fig24.png)", ""]
    (DOC / "scale_study.md").write_text("\n".join(lines))


def main():
    if not SWEEPS:
        sys.exit(__doc__)
    cases = load_cases()
    if not cases:
        sys.exit("no complete runs in " + ", ".join(map(str, SWEEPS)))
    paper_fits, law = paper_values()
    groups = group_table(cases)
    t2 = table2(cases, groups, paper_fits)
    e16 = eq16(cases, t2, law)
    DOC.mkdir(parents=True, exist_ok=True)
    write_csv(DOC / "scale_study_groups.csv", groups)
    write_csv(DOC / "scale_study_table2.csv", t2)
    write_csv(DOC / "scale_study_eq16.csv", e16)
    figures(cases, groups, t2, e16, law, paper_fits)
    write_markdown(cases, groups, t2, e16)
    from report_sections import SCALE_STUDY
    splice_section(SCALE_STUDY, DOC)

main()
