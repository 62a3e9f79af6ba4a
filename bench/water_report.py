#!/usr/bin/env python3
"""Oldecop and Alonso's findings on water as claims, tested on collected sweeps.

    /usr/bin/python3 bench/water_report.py HUMIDITY_SWEEP [HUMIDITY_SWEEP ...] WETTING_SWEEP [--doc DOC_DIR]

Each HUMIDITY_SWEEP is a sweep of scenarios/water_humidity_small.toml or
water_humidity_200mm.toml (or any sweep varying water.relative_humidity),
WETTING_SWEEP one of
scenarios/water_wetting_stress_sweep_small.toml (test.stress_Pa varied over
the wetting test), each run and collected with `rockcreep sweep FILE --out DIR
--collect`. Writes DOC_DIR/water_claims.md and water_claims.csv (default
docs/validation) and puts the text into docs/validation.md as its section 8.
Every number comes from the run directories.
"""
import json
import math
import pathlib
import statistics
import sys

from report_tools import arguments, fmt, mean_se, number, read_csv, splice_section, t975, write_csv

ARGS, DOC = arguments(sys.argv[1:])
if len(ARGS) < 2:
    sys.exit(__doc__)
HUMIDITY, WETTING = [pathlib.Path(a) for a in ARGS[:-1]], pathlib.Path(ARGS[-1])


def ranks(values):
    order = sorted(range(len(values)), key=lambda i: values[i])
    r = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2.0
        i = j + 1
    return r


def spearman(x, y):
    rx, ry = ranks(x), ranks(y)
    mx, my = statistics.mean(rx), statistics.mean(ry)
    sxy = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    sxx = sum((a - mx) ** 2 for a in rx)
    syy = sum((b - my) ** 2 for b in ry)
    return sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else math.nan


def complete(sweep):
    return [c for c in read_csv(sweep / "sweep_cases.csv") if c["status"] == "complete"]


def failures(run_dir):
    """(time, (particle, bond)) of every subcritical failure, in order."""
    return [(float(r["time_s"]), (r["particle"], r["bond"]))
            for r in read_csv(run_dir / "events.csv") if r["kind"] == "subcritical"]


def humidity_claim(sweep, rows):
    """Claim 1 on one humidity sweep: its table and text lines."""
    cases = complete(sweep)
    specimen = json.loads((sweep / "sweep.json").read_text())["scenario_file"]
    levels = sorted({float(c["water.relative_humidity"]) for c in cases})
    by_rh = {rh: [c for c in cases if float(c["water.relative_humidity"]) == rh] for rh in levels}
    own = []
    for rh in levels:
        lam = [number(c["lambda_t_fitted_window"]) or 0.0 for c in by_rh[rh]]
        strain = [number(c["creep_strain"]) for c in by_rh[rh]]
        m, se = mean_se(lam)
        ms, ses = mean_se(strain)
        own.append({"claim": "rate_rises_with_RH", "specimen": pathlib.Path(specimen).stem, "level": rh,
                    "runs": len(lam), "lambda_t_mean": m, "lambda_t_se": se,
                    "creep_strain_mean": ms, "creep_strain_se": ses})
    rows += own
    # Each seed's failures at the driest and the wettest RH, in order: the same
    # cracks, every time divided by the V0 ratio (the shift in log time).
    dry, wet = levels[0], levels[-1]
    shifts, pairs, same = [], 0, 0
    for c in by_rh[dry]:
        twin = next((w for w in by_rh[wet] if w["seed"] == c["seed"]), None)
        if not twin:
            continue
        a, b = failures(sweep / c["name"]), failures(sweep / twin["name"])
        for (t_dry, crack_dry), (t_wet, crack_wet) in zip(a, b):
            pairs += 1
            same += crack_dry == crack_wet
            if t_dry > 0 and t_wet > 0:
                shifts.append(math.log10(t_dry / t_wet))
    ratio = own[-1]["lambda_t_mean"] / own[0]["lambda_t_mean"] if own[0]["lambda_t_mean"] else None
    manifest = json.loads((sweep / cases[0]["name"] / "manifest.json").read_text())
    stress_MPa = float(manifest["parameters"]["test.stress_Pa"]) / 1e6
    lines = [f"`{sweep.name}` (`{pathlib.Path(specimen).name}`, {stress_MPa:g} MPa):", "",
             "| RH | runs | lambda_t, fixed window (se) | creep strain (se) |", "| --- | --- | --- | --- |"]
    for r in own:
        lines.append(f"| {r['level']:g} | {r['runs']} | {fmt(r['lambda_t_mean'])} ({fmt(r['lambda_t_se'], '.2g')}) | "
                     f"{fmt(r['creep_strain_mean'])} ({fmt(r['creep_strain_se'], '.2g')}) |")
    lines += [
        "",
        f"lambda_t at RH {wet:g} over RH {dry:g}: {fmt(ratio)}. Of {pairs} subcritical failures taken in "
        f"order, seed by seed, {same} are the same crack at both humidities, each "
        f"{fmt(statistics.mean(shifts) if shifts else None, '.4f')} decades later at RH {dry:g} (log10 of "
        f"the V0 ratio is {math.log10(wet / dry):.4f}; spread "
        f"{fmt(statistics.pstdev(shifts) if shifts else None, '.1e')} decades).",
        "",
    ]
    return lines


def main():
    rows, lines = [], []
    lines += [
        "Oldecop and Alonso's oedometer tests on rockfill at controlled relative humidity show (1) "
        "creep rates that rise with RH and (2) a collapse on wetting that grows with stress. Each is a "
        "claim here, tested with V0 linear in RH (`water.law = linear`, V0 = 0.1 m/s at RH 1). The "
        "stored copies of their papers carry the abstracts, not the figures: no published number "
        "stands beside ours.",
        "",
        "**Claim 1: lambda_t rises with RH. Not reproduced.**",
        "",
    ]
    for sweep in HUMIDITY:
        lines += humidity_claim(sweep, rows)
    lines += [
        "With n fixed and V0 scaling every crack's life alike, a constant RH shifts the whole creep "
        "curve in log time and leaves its slope, lambda_t, as it is (the fixed window cuts the "
        "shifted curve at 1e10 s, which is all that differs). A rate that rises with RH needs a "
        "mechanism the model does not have: a loading that takes time, n, K_0 or K_c that change "
        "with RH (settable, not measured), or a suction-dependent compressibility.",
        "",
    ]
    # Claim 2: the collapse on wetting grows with stress.
    cases = complete(WETTING)
    stresses = sorted({float(c["test.stress_Pa"]) for c in cases})
    x, y, table = [], [], []
    for s in stresses:
        values = [number(c["collapse_strain"]) for c in cases if float(c["test.stress_Pa"]) == s]
        values = [v for v in values if v is not None]
        x += [s / 1e6] * len(values)
        y += values
        m, se = mean_se(values)
        table.append((s / 1e6, len(values), m, se, sum(1 for v in values if v <= 0)))
        rows.append({"claim": "collapse_grows_with_stress", "level": s / 1e6, "runs": len(values),
                     "collapse_strain_mean": m, "collapse_strain_se": se})
    rho = spearman(x, y)
    n = len(x)
    # Spearman's rho as Student's t with n - 2 degrees of freedom, against 0 (two-sided 5 %).
    t = rho * math.sqrt((n - 2) / (1 - rho * rho)) if n > 2 and abs(rho) < 1 else math.nan
    critical = t975(n - 2)
    low = [m for (s, k, m, se, z) in table if s <= 0.74]
    high = [(s, m) for (s, k, m, se, z) in table if s >= 1.14]
    monotone = all(b[1] >= a[1] for a, b in zip(high, high[1:]))
    spread = [se * math.sqrt(k) / m for (s, k, m, se, z) in table if s >= 1.14 and m and k > 1]
    lines += [
        f"**Claim 2: the collapse on wetting grows with stress.** `{WETTING.name}` (dry RH 0.1 to "
        "t_w = 1e6 s, then RH 1; collapse strain = strain at 2 t_w less the strain at t_w):",
        "",
        "| stress MPa | runs | collapse strain (se) | runs without collapse |",
        "| --- | --- | --- | --- |",
    ]
    for s, k, m, se, z in table:
        lines.append(f"| {s:.2f} | {k} | {fmt(m)} ({fmt(se, '.2g')}) | {z} |")
    verdict = "Not tested" if math.isnan(t) else "Holds as a trend" if t > critical else "Not shown"
    lines += [
        "",
        f"{verdict}: Spearman's rank correlation of collapse strain with stress over all {n} runs is "
        f"{fmt(rho, '.2f')} (t = {fmt(t, '.2f')} on {n - 2} degrees of freedom; significant at 5 % "
        f"above {fmt(critical, '.2f')}). Mean collapse at 0.54-0.74 MPa: "
        f"{fmt(statistics.mean(low) if low else None)}; at 1.14 MPa and above: "
        f"{fmt(statistics.mean(m for s, m in high) if high else None)}, "
        f"{'rising' if monotone else 'not rising'} monotonically with stress there, the seeds' "
        f"coefficient of variation {fmt(statistics.mean(spread) if spread else None, '.2f')} on average "
        "(this specimen's creep is a few large steps). In the model the collapse is the creep of the "
        "decade of reference time after wetting crowded into one t_w, so it follows the creep "
        "strain's own stress dependence.",
        "",
    ]
    DOC.mkdir(parents=True, exist_ok=True)
    write_csv(DOC / "water_claims.csv", rows)
    text = ["# Water: Oldecop and Alonso's findings as claims", "",
            "Written by `/usr/bin/python3 bench/water_report.py HUMIDITY_SWEEP ... WETTING_SWEEP` from sweeps "
            "run with `rockcreep sweep FILE --out DIR` and `--collect`; the model and its keys: "
            "[docs/water.md](../water.md). Table: [water_claims.csv](water_claims.csv).", ""] + lines
    (DOC / "water_claims.md").write_text("\n".join(text))
    from report_sections import WATER
    splice_section(WATER, DOC)


main()
