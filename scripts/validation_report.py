#!/usr/bin/env python3
"""Helper of scripts/validate.sh: writes the study files, picks the cases to
run, and writes docs/validation.md and docs/validation/*.csv from the runs.

    python3 scripts/validation_report.py files --stage base|calibration|prediction
    python3 scripts/validation_report.py ctest-regex
    python3 scripts/validation_report.py cases factors STRESS [STRESS...]
    python3 scripts/validation_report.py report

Reads ROOT (the repository), OUT (the validation directory), ROCKCREEP and the
seed counts from the environment (validate.sh sets them). Every number of the
report is read from the run directories, the collected sweep tables, the
calibration's calibration.json, ctest's log and data/paper_results.toml.
"""
import csv
import functools
import json
import math
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tomllib

ROOT = pathlib.Path(os.environ.get("ROOT", pathlib.Path(__file__).resolve().parent.parent))
OUT = pathlib.Path(os.environ.get("OUT", "runs/validation"))
ROCKCREEP = os.environ.get("ROCKCREEP", str(ROOT / "build" / "rockcreep"))
SEEDS = int(os.environ.get("SEEDS", "5"))
PRED_SEEDS = int(os.environ.get("PRED_SEEDS", "5"))
CAL_SEEDS = int(os.environ.get("CAL_SEEDS", "4"))
CRUSH_SEEDS = int(os.environ.get("CRUSH_SEEDS", "5"))
REF_SEEDS = int(os.environ.get("REF_SEEDS", "5"))
B_MAX = int(os.environ.get("B_MAX", "1"))
LARGE_B_SEEDS = int(os.environ.get("LARGE_B_SEEDS", "3"))
PAPER_SEEDS = int(os.environ.get("PAPER_SEEDS", "3"))
SPECIMEN = os.environ.get("SPECIMEN", "oedometer_120mm.toml")
JOBS = int(os.environ.get("JOBS", "1"))
STUDY = OUT / "study"

ALL_STRESSES = [0.54e6, 0.74e6, 1.14e6, 1.34e6, 1.54e6, 1.74e6, 1.94e6]
STRESSES = ALL_STRESSES  # the factor sweep's [vary]; which of them run is chosen per row
BASE = {"numerics.profile": "default"}
# One factor at a time against the baseline (the defaults).
FACTORS = [
    ("baseline", "the defaults (Table 1, hexagon cells, soft contacts in static equilibrium carrying the bonds, "
     "dormant closed cracks, rigid-cell strain)", dict(BASE)),
    ("elastic", "`test.elastic_strain=true` (the bonds' elastic strain added)", {**BASE, "test.elastic_strain": True}),
    ("text_params", "`crack.parameter_set=text` (K_c 1.0 MPa m^0.5, K_0 0.3 K_c)", {**BASE, "crack.parameter_set": "text"}),
    ("disk", "`sample.cell_shape=disk`", {**BASE, "sample.cell_shape": "disk"}),
    ("min_energy", "`contact.bond_load=min_energy` (bond loads from the min-energy solve on the soft geometry)",
     {**BASE, "contact.bond_load": "min_energy"}),
    ("closed_shear", "`crack.closed=shear`", {**BASE, "crack.closed": "shear"}),
    ("closed_shear_friction", "`crack.closed=shear_friction`", {**BASE, "crack.closed": "shear_friction"}),
    ("reference", "`numerics.profile=reference` (tolerance / 10, a collision every iteration)",
     {"numerics.profile": "reference"}),
    ("rigid_contacts", "`numerics.profile=fast` (Box2D's rigid contacts, min_energy bond loads)", {"numerics.profile": "fast"}),
    ("growth_cap", "`crack.max_grown_length_ratio=0.1` (a growing crack stops at l = A D; one that would reach "
     "K_c only past it is arrested)", {**BASE, "crack.max_grown_length_ratio": 0.1}),
]
SPECIMENS = {"oedometer_small.toml": "60 x 60 mm, 5-10 mm grading",
             "oedometer_120mm.toml": "120 x 120 mm, 5-40 mm grading, the issue's reduced specimen"}
# The calibration's specimen: the 60 mm one by default, whose seed scatter is a
# third of the 120 mm one's (coefficient of variation of lambda_t 0.4 against 1.2).
CAL_SPECIMEN = os.environ.get("CAL_SPECIMEN", "oedometer_small.toml")
CAL_BASELINE = {"crack.n": 25}  # the corner probe's baseline row: the default value, named
SPECIMEN_SHORT = {"oedometer_small.toml": "60 mm", "oedometer_120mm.toml": "120 mm"}.get(SPECIMEN, SPECIMEN)
# Candidate parameters for the lambda_t calibration, probed at one corner each
# (the baseline is the other): (key, corner, lower bound, upper bound).
CANDIDATES = [
    ("crack.n", 100, 25, 100),
    ("crack.threshold_Pa_sqrt_m", 0.35e6, 0.15e6, 0.35e6),
    ("crack.A", 0.05, 0.05, 0.1),
]
CTEST_SUITES = ["StressIntensity", "Mts", "Charles", "CreepClock", "CrackLength", "MinEnergy",
                "MinEnergyDisplacement", "BondNetwork", "BondLoads", "Relaxation", "Split", "Cluster",
                "FitLine", "FitWeibull", "MeanRankSurvival", "FitSizeEffect", "StressLaw", "SizeLaw",
                "PowerLawFit", "LogTimeSlope", "Oedometer.StrainIsRigidPlusElastic", "QuasiStatic"]
CRUSH_A = [0.1, 0.3, 0.5, 0.7]
CRUSH_S = [0.05, 0.1, 0.2]
CRUSH_ANGLES = [0, 30, 60, 90]  # particle.orientation_deg of the resting-angle series
CRUSH_REFINEMENTS = [2, 3]  # particle.refinement of the resolution study (1 is the grid)


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return repr(v)


def paper():
    return tomllib.loads((ROOT / "data" / "paper_results.toml").read_text())


def paper_fit(label="dem_scale_1"):
    for f in paper()["lambda_t_fit"]:
        if f["label"] == label:
            return f
    raise KeyError(label)


def paper_lambda(stress_pa, label="dem_scale_1"):
    f = paper_fit(label)
    return f["a"] * (stress_pa / 1e6) ** f["b"]


def eq16(d_max_m):
    law = paper()["lambda_t_size_law"][0]
    d = d_max_m / law["size_unit_m"]
    return law["a_coefficient"] * d ** law["a_exponent"], law["b_slope"] * math.log(d) + law["b_intercept"]


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


def sweep_text(scenario, seeds, fixed, rows=None, vary=None, comment=""):
    lines = [f"# {comment}" if comment else "# written by scripts/validate.sh",
             f'scenario = "{ROOT / "scenarios" / scenario}"', f"seeds = {seeds}", "", "[set]"]
    lines += [f"{k} = {toml_value(v)}" for k, v in fixed.items()]
    if vary:
        lines += ["", "[vary]"] + [f"{k} = {toml_value(v)}" for k, v in vary.items()]
    for row in rows or []:
        lines += ["", "[[rows]]"] + [f"{k} = {toml_value(v)}" for k, v in row.items()]
    return "\n".join(lines) + "\n"


QUIET_OEDO = {"output.vtk": False, "output.tables": False}
QUIET_CRUSH = {"output.vtk": False, "output.curves": False, "output.tables": False, "test.threads": 1}


def read_csv(path):
    if not pathlib.Path(path).exists():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(x):
    try:
        v = float(x)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def calibration_baseline():
    """The corner probe's baseline group (the default parameters on CAL_SPECIMEN)."""
    key, value = next(iter(CAL_BASELINE.items()))
    return next((g for g in read_csv(OUT / "corners" / "sweep_groups.csv") if num(g.get(key)) == value), None)


def corner_results():
    """Per candidate: mean and se of lambda_t_paper_t1 at its corner (corner sweep)."""
    groups = read_csv(OUT / "corners" / "sweep_groups.csv")
    out = {}
    for g in groups:
        for key, corner, *_ in CANDIDATES:
            if g.get(key, "") not in ("", None) and num(g[key]) is not None and abs(num(g[key]) - corner) < 1e-9 * max(1, abs(corner)):
                out[key] = g
    return out


def factor_groups():
    """Per factor name and stress: the group row of the factor sweep."""
    groups = read_csv(OUT / "factors" / "sweep_groups.csv")
    by = {}
    for g in groups:
        for name, _, sets in FACTORS:
            if all(str(g.get(k, "")).strip('"') == str(toml_value(v)).strip('"') or
                   (num(g.get(k)) is not None and isinstance(v, (int, float)) and not isinstance(v, bool) and num(g.get(k)) == v)
                   for k, v in sets.items()) and \
               all(g.get(k, "") == "" for k in factor_keys() if k not in sets):
                by[(name, num(g["test.stress_Pa"]))] = g
    return by


def large_groups():
    """The baseline on the 200 mm specimen at 1.14 MPa: that group of the b sweep."""
    return [g for g in read_csv(OUT / "large_b" / "sweep_groups.csv") if num(g.get("test.stress_Pa")) == 1.14e6]


def factor_keys():
    keys = []
    for _, _, sets in FACTORS:
        for k in sets:
            if k not in keys:
                keys.append(k)
    return keys


def target_lambda():
    return paper_lambda(1.14e6)


# ---------------------------------------------------------------- files

def stage_base():
    rows = [sets for _, _, sets in FACTORS]
    write(STUDY / "factors.toml", sweep_text(
        SPECIMEN, SEEDS, QUIET_OEDO, rows=rows, vary={"test.stress_Pa": STRESSES},
        comment="factor study: one factor at a time, three stresses (cases run selectively by validate.sh)"))
    corner_rows = [dict(CAL_BASELINE)] + [{key: corner} for key, corner, *_ in CANDIDATES]
    write(STUDY / "corners.toml", sweep_text(
        CAL_SPECIMEN, CAL_SEEDS, {**QUIET_OEDO, **BASE, "test.stress_Pa": 1.14e6}, rows=corner_rows,
        comment="corner probe of the lambda_t calibration candidates"))
    write(STUDY / "large_b.toml", sweep_text(
        "oedometer_creep.toml", max(LARGE_B_SEEDS, 1), {**QUIET_OEDO, **BASE},
        vary={"test.stress_Pa": ALL_STRESSES},
        comment="b of the baseline on the 200 mm specimen (5-40 mm grading), the seven stresses"))
    write(STUDY / "paper_specimen.toml", sweep_text(
        "oedometer_paper_specimen.toml", max(PAPER_SEEDS, 1), {**QUIET_OEDO, **BASE, "test.stress_Pa": 1.14e6},
        comment="the paper's specimen (550 clusters, porosity 0.33) at 1.14 MPa"))
    write(STUDY / "crush_grid.toml", sweep_text(
        "single_particle_crush.toml", CRUSH_SEEDS, QUIET_CRUSH, vary={"crack.A": CRUSH_A, "crack.s": CRUSH_S},
        comment="crushing: sigma_0 and m over A and s (Figs. 6-7)"))
    write(STUDY / "crush_refined.toml", sweep_text(
        "single_particle_crush.toml", CRUSH_SEEDS, QUIET_CRUSH,
        vary={"particle.refinement": CRUSH_REFINEMENTS, "crack.A": CRUSH_A, "crack.s": CRUSH_S},
        comment="crushing: the A x s grid with cells 2 and 3 times smaller at the same D (resolution)"))
    write(STUDY / "crush_fixed.toml", sweep_text(
        "single_particle_crush.toml", CRUSH_SEEDS, {**QUIET_CRUSH, "particle.random_orientation": False},
        vary={"crack.A": CRUSH_A, "crack.s": CRUSH_S},
        comment="crushing: the A x s grid with every particle resting at the same angle (0 deg)"))
    write(STUDY / "crush_angles.toml", sweep_text(
        "single_particle_crush.toml", CRUSH_SEEDS, {**QUIET_CRUSH, "particle.random_orientation": False},
        vary={"particle.orientation_deg": CRUSH_ANGLES},
        comment="crushing: A 0.5, s 0.1 at one resting angle each, several angles"))
    write(STUDY / "crush_size.toml", sweep_text(
        "single_particle_size_series.toml", CRUSH_SEEDS, QUIET_CRUSH, vary={"particle.shape": ["c"]},
        comment="crushing: size effect (Fig. 8), shape c, A 0.5, s 0.1"))


def chosen_candidate():
    """The first candidate whose corner brackets the target with the baseline."""
    base = calibration_baseline()
    corners = corner_results()
    target = target_lambda()
    base_mean = num(base["lambda_t_paper_t1_mean"]) if base else None
    for key, corner, lo, hi in CANDIDATES:
        g = corners.get(key)
        if not g or base_mean is None:
            continue
        m = num(g["lambda_t_paper_t1_mean"])
        if m is not None and (m - target) * (base_mean - target) <= 0:
            return key, lo, hi
    return None


def stage_calibration():
    pick = chosen_candidate()
    path = STUDY / "calibration.toml"
    if pick is None:
        if path.exists():
            path.unlink()
        return
    key, lo, hi = pick
    text = "\n".join([
        "# calibration of lambda_t (Eq. 14 as the paper words it) at 1.14 MPa to Table 2, scale 1",
        f'scenario = "{ROOT / "scenarios" / CAL_SPECIMEN}"', f"seeds = {CAL_SEEDS}", "", "[set]",
        *[f"{k} = {toml_value(v)}" for k, v in {**QUIET_OEDO, **BASE, "test.stress_Pa": 1.14e6}.items()], "",
        "[[parameter]]", f'key = "{key}"', f"min = {lo!r}", f"max = {hi!r}", "",
        "[[target]]", 'quantity = "lambda_t_paper_t1"', f"value = {target_lambda():.4g}", f'parameter = "{key}"', "",
        "[search]", "max_evaluations = 5", "probe_corners = false", ""])
    write(path, text)


def calibration_result():
    p = OUT / "calibration" / "calibration.json"
    if not p.exists():
        return None
    return json.loads(p.read_text())


def stage_prediction():
    cal = calibration_result()
    path = STUDY / "prediction.toml"
    if not cal or not cal.get("parameters"):
        return
    par = cal["parameters"][0]
    fitted = float(f"{par['fitted']:.3g}")
    write(path, sweep_text(
        CAL_SPECIMEN, PRED_SEEDS, {**QUIET_OEDO, **BASE, par["key"]: fitted}, vary={"test.stress_Pa": ALL_STRESSES},
        comment=f"prediction: {par['key']} calibrated at 1.14 MPa ({fitted}), the seven stress levels"))


def list_cases(sweep):
    text = subprocess.run([ROCKCREEP, "sweep", str(sweep), "--list"], check=True, capture_output=True,
                          text=True).stdout
    cases = []
    for line in text.splitlines():
        parts = line.split()
        if parts and parts[0].isdigit():
            cases.append({"index": int(parts[0]), "group": int(parts[1]), "name": parts[2], "line": line})
    return cases


def b_qualified():
    """Factors whose lambda_t_paper_t1 at 1.14 MPa differs from the baseline's by a
    factor 1.5 or 2 standard errors, as (failures at 1.14 MPa, name), cheapest first."""
    groups = factor_groups()
    base = groups.get(("baseline", 1.14e6))
    out = []
    if not base:
        return out
    bm, bse = num(base["lambda_t_paper_t1_mean"]), num(base["lambda_t_paper_t1_se"]) or 0
    for name, _, _ in FACTORS[1:]:
        g = groups.get((name, 1.14e6))
        if not g or name in ("reference", "elastic"):
            continue
        m, se = num(g["lambda_t_paper_t1_mean"]), num(g["lambda_t_paper_t1_se"]) or 0
        if m is None or bm is None or m <= 0:
            continue
        z = (m - bm) / math.hypot(se, bse) if (se or bse) else 0
        if max(m / bm, bm / m) >= 1.5 or abs(z) >= 2:
            out.append((num(g.get("failures_mean")) or 0, name))
    return sorted(out)


def b_factors():
    env = os.environ.get("B_FACTORS", "auto")
    if env != "auto":
        return [x for x in env.split(",") if x]
    # the B_MAX cheapest of the factors that move lambda_t (cost: failures per run)
    return ["baseline"] + [n for _, n in b_qualified()[:B_MAX]]


def cmd_cases(args):
    sweep = STUDY / f"{args[0]}.toml"
    reference = "--reference" in args
    stresses = [float(s) for s in args[1:] if not s.startswith("--")]
    if reference:
        names = ["reference"]
    elif 1.14e6 in stresses:
        names = [n for n, _, _ in FACTORS if n != "reference"]
    else:
        names = b_factors()
        if os.environ.get("B_FACTORS", "auto") == "auto":
            (OUT / "b_factors.txt").write_text(",".join(names) + "\n")
    picked = []
    for c in list_cases(sweep):
        # the group order is rows x stresses
        row, stress = divmod(c["group"], len(STRESSES))
        name = FACTORS[row][0]
        seed = int(re.search(r"seed-(\d+)$", c["name"]).group(1))
        if STRESSES[stress] in stresses and name in names:
            if name == "reference" and seed > REF_SEEDS:
                continue
            picked.append(str(c["index"]))
    print(" ".join(picked))


# ---------------------------------------------------------------- report

def fmt(x, digits=3):
    if x is None:
        return "n/a"
    if x == 0:
        return "0"
    if abs(x) >= 1e4 or abs(x) < 1e-2:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}"


def ms(g, key, digits=3):
    """mean ± sd (n) of a group's figure."""
    if not g:
        return "not run"
    m, sd, n = num(g.get(f"{key}_mean")), num(g.get(f"{key}_sd")), num(g.get(f"{key}_count"))
    if m is None:
        return "n/a"
    n = int(n or 0)
    return f"{fmt(m, digits)} ± {fmt(sd, 2) if sd is not None else '–'} ({n})"


def ctest_rows():
    rows = []
    log = OUT / "ctest.log"
    if not log.exists():
        return rows
    for line in log.read_text().splitlines():
        m = re.search(r"Test\s+#\d+: (\S+) \.+\**\s*(Passed|Failed|\*\*\*Failed|Not Run|\*\*\*Exception.*?|Skipped)\s+([\d.]+) sec", line)
        if m:
            rows.append({"test": m.group(1), "result": "passed" if m.group(2) == "Passed" else m.group(2).strip("*").lower(),
                         "seconds": m.group(3)})
    return rows


def write_csv(path, rows, fields=None):
    path.parent.mkdir(parents=True, exist_ok=True)
    if not rows:
        return
    fields = fields or list(rows[0].keys())
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)


def env_info():
    info = {}
    p = OUT / "environment.txt"
    if p.exists():
        for line in p.read_text().splitlines():
            if "=" in line:
                k, v = line.split("=", 1)
                info[k] = v
    return info


def run_wall_times(directory):
    """Sum and count of wall_time_s of the complete runs under a directory."""
    total, count = 0.0, 0
    for m in pathlib.Path(directory).glob("**/manifest.json"):
        try:
            j = json.loads(m.read_text())
        except (OSError, ValueError):
            continue
        if j.get("status") == "complete" and isinstance(j.get("wall_time_s"), (int, float)) and "kind" in j and j.get("kind") != "calibration":
            total += j["wall_time_s"]
            count += 1
    return total, count


def fits_by_series(directory):
    return {f["series"]: f for f in read_csv(pathlib.Path(directory) / "sweep_fits.csv")}


def series_key(sets):
    """The series text of a factor row as sweep_fits.csv names it (parameters but the stress)."""
    return sets


def find_fit(fits, sets):
    for series, f in fits.items():
        ok = True
        for k, v in sets.items():
            if f"{k}={toml_value(v)}" not in series and f"{k}={v}" not in series:
                ok = False
        others = [k for k in factor_keys() if k not in sets and f"{k}=" in series]
        if ok and not others:
            return f
    return None


def fit_text(f):
    """An Eq. 15 fit row of sweep_fits.csv as text: a and b with their 95 % intervals, R^2."""
    return (f"a = {float(f['a']):.3g} ({float(f['a_low']):.3g} to {float(f['a_high']):.3g}), "
            f"b = {float(f['b']):.2f} ({float(f['b_low']):.2f} to {float(f['b_high']):.2f}), "
            f"R^2 = {float(f['r_squared']):.2f}")


def ratio_z(g, base, key="lambda_t_paper_t1"):
    if not g or not base:
        return None, None
    m, se = num(g.get(f"{key}_mean")), num(g.get(f"{key}_se")) or 0
    bm, bse = num(base.get(f"{key}_mean")), num(base.get(f"{key}_se")) or 0
    if m is None or bm is None or bm == 0:
        return None, None
    z = (m - bm) / math.hypot(se, bse) if (se or bse) else None
    return m / bm, z


def cmd_report():
    docs = ROOT / "docs"
    csvdir = docs / "validation"
    csvdir.mkdir(parents=True, exist_ok=True)
    info = env_info()
    pap = paper()
    target = target_lambda()
    b_paper = paper_fit()["b"]
    L = []
    add = L.append

    # ---- timing
    invocations = []
    inv_path = OUT / "invocations.txt"
    if inv_path.exists():
        for line in inv_path.read_text().splitlines():
            parts = line.split()
            if len(parts) >= 3:
                invocations.append(parts)
    wall_total = sum(int(p[2]) for p in invocations if p[2].isdigit())
    interrupted = sum(len(p) > 3 and p[3] == "interrupted" for p in invocations)
    unfinished = sum(not p[2].isdigit() for p in invocations)
    runs_wall, runs_count = run_wall_times(OUT)

    add("# Validation against the paper")
    add("")
    add("Written by `bash scripts/validate.sh OUTDIR` from the runs it made; "
        "every number below is read from those runs, ctest's log, and `data/paper_results.toml`. "
        "Running the command again skips complete runs and rewrites this file, but for sections "
        "6-8: each comes from its own study's sweeps and script, named there, and is kept. "
        "Those sweeps ran on builds up to commit 6199a6c, whose FIRE collided after 1 um of "
        "travel and stepped at most 1.0 (the defaults are 4 um and 1.5: the same ensemble statistics, not "
        "the same runs; docs/numerics.md \"Travel between collision passes\").")
    add("")
    add(f"- machine: {info.get('cpu', 'n/a')}, {info.get('cores', '?')} cores, {info.get('os', '')}, "
        f"kernel {info.get('kernel', '')}; load average at start {info.get('load_at_start', '?')}, "
        f"at end {info.get('load_at_end', '?')} (the cores were shared with other jobs: wall times are upper bounds)")
    add(f"- git commit: `{info.get('commit', 'n/a')}`" + (" (with uncommitted changes)" if info.get("dirty", "0") != "0" else ""))
    add(f"- program: `{info.get('program', 'n/a')}`")
    if invocations:
        add(f"- run time: this invocation {info.get('wall_s', '?')} s; "
            f"{len(invocations)} invocation(s) of the script ({interrupted} of them stopped and resumed by the "
            f"next" + (f", {unfinished} with no end recorded" if unfinished else "") + f"), {wall_total} s in all "
            f"({wall_total / 60:.1f} min wall, {JOBS} run(s) at a time); "
            f"the {runs_count} complete runs it used took {runs_wall:.0f} s ({runs_wall / 60:.1f} min) by their manifests")
    add(f"- specimen of the factor study: `scenarios/{SPECIMEN}` ({SPECIMENS.get(SPECIMEN, 'see the file')}); "
        f"the baseline was also run on the paper's 200 mm specimen size ({LARGE_B_SEEDS} seeds per stress at "
        f"the seven stresses) and on the paper's specimen "
        f"({PAPER_SEEDS} seeds; section 2b)")
    ref_note = ("; fewer because its tolerance of 1e-4 is not always reachable: relaxations stall at the 100,000-"
                "iteration cap, docs/numerics.md" if REF_SEEDS < SEEDS else "")
    add(f"- seeds: {SEEDS} per factor point (the reference-tolerance row: {REF_SEEDS}{ref_note}), {CAL_SEEDS} per calibration "
        f"evaluation, {PRED_SEEDS} per predicted stress, {CRUSH_SEEDS} batches of 30 particles per crushing point; "
        "± is the sample standard deviation over seeds, (n) the number of complete seeds")
    add("- equilibrium: the default (`numerics.profile=default`: soft contacts brought to static equilibrium, "
        "docs/numerics.md; within 0.7 standard errors of its reference in the ensemble) for every "
        "creep run but the rows that name another profile; `output.vtk=false`, `output.tables=false`")
    add("")

    # ---- 1 ctest
    rows = ctest_rows()
    write_csv(csvdir / "closed_form_tests.csv", rows, ["test", "result", "seconds"])
    passed = sum(r["result"] == "passed" for r in rows)
    add("## 1. Closed-form checks")
    add("")
    add(f"`ctest -R '{ctest_regex()}'`: {passed} of {len(rows)} passed "
        "(the unit tests against closed forms and hand calculations: SIF, MTS angle, Charles' law growth and "
        "lifetime, creep clock, min-energy forces and displacements of columns and packings, bond networks, "
        "splits, the Weibull, Eq. 15 and Eq. 16 fits). CSV: `docs/validation/closed_form_tests.csv`.")
    add("")
    add("| test | result | s |")
    add("| --- | --- | --- |")
    for r in rows:
        add(f"| {r['test']} | {r['result']} | {r['seconds']} |")
    add("")

    # ---- 2 factor study
    groups = factor_groups()
    base = groups.get(("baseline", 1.14e6))
    fits = fits_by_series(OUT / "factors")
    # the cases and groups that ran (the sweep file lists every row x stress)
    fg = [g for g in read_csv(OUT / "factors" / "sweep_groups.csv") if num(g.get("complete"))]
    write_csv(csvdir / "factor_groups.csv", fg)
    fc = [c for c in read_csv(OUT / "factors" / "sweep_cases.csv") if c.get("status") == "complete"]
    write_csv(csvdir / "factor_cases.csv", fc)
    if (OUT / "factors" / "sweep_fits.csv").exists():
        shutil.copy(OUT / "factors" / "sweep_fits.csv", csvdir / "factor_fits.csv")
    d_max = None
    for f in fits.values():
        d_max = num(f.get("d_max_m")) or d_max
    if d_max is None:
        for c in read_csv(OUT / "factors" / "sweep_cases.csv"):
            pass
    bf = [name for name, _, sets in FACTORS if find_fit(fits, sets)]
    add("## 2. Factor study (1.14 MPa; b over 0.54-1.94 MPa)")
    add("")
    add("One factor at a time against the baseline, `rockcreep sweep` of `OUTDIR/study/factors.toml` "
        "(rows x the seven stresses x seeds; only the cases named here run, JOBS at a time with `--case`), "
        "collected with `--collect`. "
        f"Every factor ran at 1.14 MPa; the baseline at "
        + ", ".join(f"{st / 1e6:.2f}" for st in STRESSES if groups.get(("baseline", st)) and num(groups[("baseline", st)].get("complete")))
        + f" MPa (for b), and 0.54 and "
        f"1.94 MPa as well for: {', '.join(n for n in bf if n != 'baseline') or 'none'}. "
        f"The factors whose lambda_t_paper_t1 at 1.14 MPa differs from the baseline's by a factor 1.5 or more or "
        f"by 2 standard errors are {', '.join(n for _, n in b_qualified()) or 'none'}; of those "
        + (f"the {B_MAX} cheapest (fewest failures per run) got a b, the rest" if B_MAX else "none got a b (B_MAX = 0)")
        + " was cut to fit the budget"
        + (f" ({', '.join(n for _, n in b_qualified()[B_MAX:])}: "
           f"{', '.join(fmt(c) for c, _ in b_qualified()[B_MAX:])} failures per run at 1.14 MPa)" if b_qualified()[B_MAX:] else "")
        + ". "
        "b is the collected Eq. 15 fit (weighted by the seed standard errors, 95 % interval) of `lambda_t` "
        "(Eq. 14, t1 = first subcritical failure) on the group means. Strains are the rearrangement of rigid "
        "cells plus the contacts' compression (soft contacts), and the bonds' elastic part where the row says "
        "elastic. The specimen factor (the paper's specimen, 200 mm) is in section 2b.")
    add("")
    add("| factor | lambda_t_paper_t1 | lambda_t_fitted_window | ratio to baseline (z) | b (95 %) | instantaneous strain | creep strain | clusters broken | Hardin B_r | failures |")
    add("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    factor_rows = []
    for name, text, sets in FACTORS:
        g = groups.get((name, 1.14e6))
        r, z = ratio_z(g, base)
        f = find_fit(fits, sets)
        b = f"{float(f['b']):.2f} ({float(f['b_low']):.2f} to {float(f['b_high']):.2f})" if f else "not run"
        rz = f"{r:.2f} ({z:+.1f})" if r is not None and z is not None and name != "baseline" else ("1" if name == "baseline" else "n/a")
        if name == "elastic" and r is not None:
            rz = f"{r:.2f} (the baseline's runs)"
        add(f"| {text} | {ms(g, 'lambda_t_paper_t1')} | {ms(g, 'lambda_t_fitted_window')} | {rz} | {b} | "
            f"{ms(g, 'instantaneous_strain')} | {ms(g, 'creep_strain')} | {ms(g, 'clusters_broken')} | "
            f"{ms(g, 'hardin_Br')} | {ms(g, 'failures')} |")
        row = {"factor": name}
        for k in ["lambda_t_paper_t1", "lambda_t_fitted_window", "lambda_t", "instantaneous_strain", "creep_strain",
                  "clusters_broken", "hardin_Br", "failures"]:
            for s in ["mean", "sd", "count"]:
                row[f"{k}_{s}"] = g.get(f"{k}_{s}", "") if g else ""
        row["ratio_lambda_t_paper_t1"] = r if r is not None else ""
        row["z"] = z if z is not None else ""
        for k in ["a", "b", "b_low", "b_high", "r_squared"]:
            row[f"fit_{k}"] = f.get(k, "") if f else ""
        factor_rows.append(row)
    a16, b16 = eq16(d_max) if d_max else (None, None)
    add(f"| **paper**, Table 2 DEM scale 1 (200 mm, d_max 40 mm) | {fmt(target)} | – | – | {b_paper:.2f} | "
        "curve only (Fig. 16), \"much larger than creep\" | curve only (Fig. 15) | curve only (Fig. 16a) | not given | not given |")
    if a16:
        add(f"| **paper**, Eq. 16 at our d_max = {d_max * 1e3:.0f} mm | {fmt(a16 * 1.14 ** b16)} | – | – | {b16:.2f} | | | | | |")
    add("")
    write_csv(csvdir / "factor_table.csv", factor_rows)
    # per-stress means of the b rows
    add("lambda_t (Eq. 14) by stress for the rows run at more than one stress, mean ± sd (n), and the Eq. 15 fit:")
    add("")
    add("| factor | " + " | ".join(f"{x / 1e6:.2f} MPa" for x in STRESSES) + " | a | b | R^2 |")
    add("| --- " * (len(STRESSES) + 4) + "|")
    for name, text, sets in FACTORS:
        if name not in bf:
            continue
        f = find_fit(fits, sets)
        cells = [ms(groups.get((name, s)), "lambda_t") if groups.get((name, s)) and num(groups[(name, s)].get("complete")) else "" for s in STRESSES]
        add(f"| {name} | " + " | ".join(cells) +
            (f" | {float(f['a']):.3g} | {float(f['b']):.2f} | {float(f['r_squared']):.2f} |" if f else " | | | |"))
    add("")
    # where the stress dependence goes: creep strain and e-folds of time by stress
    cases = read_csv(OUT / "factors" / "sweep_cases.csv")
    if bf:
        add("What lambda_t = creep strain / ln(t2/t1) is made of, by stress (means over seeds; e-folds = "
            "creep_strain / lambda_t_paper_t1 per seed, i.e. ln(t2/t1) of Eq. 14 as the paper words it):")
        add("")
        add("| factor | stress (MPa) | instantaneous strain | creep strain | e-folds ln(t2/t1) | failures | creep strain per failure | clusters broken |")
        add("| --- | --- | --- | --- | --- | --- | --- | --- |")
        for name, text, sets in FACTORS:
            if name not in bf:
                continue
            for st in STRESSES:
                g = groups.get((name, st))
                if not g or not num(g.get("complete")):
                    continue
                idx = g["group"]
                ef = [num(c["creep_strain"]) / num(c["lambda_t_paper_t1"]) for c in cases
                      if c["group"] == idx and c["status"] == "complete" and num(c["lambda_t_paper_t1"])]
                pf_ = [num(c["creep_strain"]) / num(c["failures"]) for c in cases
                       if c["group"] == idx and c["status"] == "complete" and num(c["failures"])]
                add(f"| {name} | {st / 1e6:.2f} | {ms(g, 'instantaneous_strain')} | {ms(g, 'creep_strain')} | "
                    f"{msl(ef)} | {ms(g, 'failures')} | {msl(pf_)} | {ms(g, 'clusters_broken')} |")
        add("")
    # the instantaneous/creep ratio with elastic strain
    ge = groups.get(("elastic", 1.14e6))
    if ge and base:
        ie, ce = num(ge.get("instantaneous_strain_mean")), num(ge.get("creep_strain_mean"))
        ib, cb = num(base.get("instantaneous_strain_mean")), num(base.get("creep_strain_mean"))
        fe, fb = num(ge.get("failures_mean")), num(base.get("failures_mean"))
        add(f"Instantaneous to creep strain, 1.14 MPa: rigid cells on soft contacts {fmt(ib)} / {fmt(cb)} = {fmt(ib / cb if cb else None)}; "
            f"with the elastic part {fmt(ie)} / {fmt(ce)} = {fmt(ie / ce if ce else None)}. "
            f"The elastic row is the same trajectory as the baseline (only `axial_strain` differs): "
            f"failures {fmt(fe)} against {fmt(fb)} (means).")
        add("")

    # ---- 2b the 200 mm specimen and the paper's
    specimen_rows = [(f"{SPECIMENS.get(SPECIMEN, SPECIMEN)} (factor study baseline)", base)]
    lg = large_groups()
    ps = read_csv(OUT / "paper_specimen" / "sweep_groups.csv")
    if lg:
        write_csv(csvdir / "large_groups.csv", lg)
        specimen_rows.append(("200 x 200 mm, 5-40 mm, deposited (`oedometer_creep.toml`)", lg[0]))
    if ps:
        shutil.copy(OUT / "paper_specimen" / "sweep_groups.csv", csvdir / "paper_specimen_groups.csv")
        specimen_rows.append(("the paper's specimen (`oedometer_paper_specimen.toml`: paper-count grading, "
                              "compacted to porosity 0.33)", ps[0]))
    if lg or ps:
        add("## 2b. The paper's specimen size and the paper's specimen (1.14 MPa)")
        add("")
        add("| specimen | clusters | porosity | lambda_t_paper_t1 | lambda_t_fitted_window | instantaneous strain | "
            "creep strain | clusters broken | Hardin B_r | failures | run wall time (s) |")
        add("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for label, gg in specimen_rows:
            add(f"| {label} | {ms(gg, 'particles', 3)} | {ms(gg, 'preparation_porosity')} | "
                f"{ms(gg, 'lambda_t_paper_t1')} | {ms(gg, 'lambda_t_fitted_window')} | "
                f"{ms(gg, 'instantaneous_strain')} | {ms(gg, 'creep_strain')} | {ms(gg, 'clusters_broken')} | "
                f"{ms(gg, 'hardin_Br')} | {ms(gg, 'failures')} | {ms(gg, 'wall_time_s')} |")
        add(f"| paper, Table 2 scale 1 (200 mm, 550 clusters, porosity 0.33) | 550 | 0.33 | {fmt(target)} | | "
            "\"much larger\" than creep | | | | | |")
        add("")
    lbg = read_csv(OUT / "large_b" / "sweep_groups.csv")
    if lbg:
        shutil.copy(OUT / "large_b" / "sweep_groups.csv", csvdir / "large_b_groups.csv")
        lbf = read_csv(OUT / "large_b" / "sweep_fits.csv")
        if lbf:
            shutil.copy(OUT / "large_b" / "sweep_fits.csv", csvdir / "large_b_fits.csv")
        lbc = read_csv(OUT / "large_b" / "sweep_cases.csv")
        done = sum(c.get("status") == "complete" for c in lbc)
        add(f"b of the baseline on the 200 mm specimen (`OUTDIR/study/large_b.toml`, {LARGE_B_SEEDS} seeds per "
            f"stress, {done} of {len(lbc)} runs complete" + (", **partial**" if done < len(lbc) else "") + "):")
        add("")
        add("| stress (MPa) | lambda_t (Eq. 14) | lambda_t_paper_t1 | paper (Table 2) | ours / paper | instantaneous strain | creep strain | failures |")
        add("| --- | --- | --- | --- | --- | --- | --- | --- |")
        for g in lbg:
            st = num(g["test.stress_Pa"])
            m = num(g.get("lambda_t_paper_t1_mean"))
            add(f"| {st / 1e6:.2f} | {ms(g, 'lambda_t')} | {ms(g, 'lambda_t_paper_t1')} | {fmt(paper_lambda(st))} | "
                f"{fmt(m / paper_lambda(st) if m else None)} | {ms(g, 'instantaneous_strain')} | "
                f"{ms(g, 'creep_strain')} | {ms(g, 'failures')} |")
        add("")
        if lbf:
            f = lbf[0]
            add(f"Eq. 15 fit (200 mm): {fit_text(f)}; the paper's scale 1: b = {b_paper:.2f}; Eq. 16 at d_max 40 mm: "
                f"b = {eq16(0.04)[1]:.2f}.")
            add("")
        steps = creep_steps(OUT / "large_b")
        if steps:
            write_csv(csvdir / "large_b_creep_steps.csv", steps)
            add("Where the creep strain comes from (200 mm, per stress over its seeds; a step is the strain increment "
                "of one creep.csv row after loading, i.e. one failure and its relaxation):")
            add("")
            add("| stress (MPa) | seeds | failures per seed | creep strain per seed | strain per step, median | "
                "share of the 3 largest steps per seed | share of the largest 10 % |")
            add("| --- | --- | --- | --- | --- | --- | --- |")
            for r in steps:
                add(f"| {r['stress_MPa']:.2f} | {r['seeds']} | {r['steps_per_seed']:.0f} | {fmt(r['creep_strain_per_seed'])} | "
                    f"{fmt(r['median_step'], 2)} | {r['share_top3_per_seed']:.2f} | {r['share_top10pct']:.2f} |")
            add("")

    growth = crack_growth(OUT / "large_b")
    if growth:
        write_csv(csvdir / "large_b_crack_growth.csv", growth)
        add("Crack length at failure (200 mm, subcritical failures over the seeds; l = 2 a, D the particle's "
            "diameter; the cracks are drawn with l/D in [0, A], A = 0.1):")
        add("")
        add("| stress (MPa) | failures | drawn l/D, median | l/D at failure, median | p90 | max | share grown past A D |")
        add("| --- | --- | --- | --- | --- | --- | --- |")
        for r in growth:
            add(f"| {r['stress_MPa']:.2f} | {r['failures']} | {r['drawn_median']:.3f} | {r['median']:.3f} | "
                f"{r['p90']:.2f} | {r['max']:.2f} | {r['share_past_A']:.2f} |")
        add("")

    # ---- 3 calibration
    add("## 3. Calibration at 1.14 MPa and prediction of the other stresses")
    add("")
    corners = corner_results()
    cal_base = calibration_baseline()
    add(f"Target: lambda_t_paper_t1 = {fmt(target)} at 1.14 MPa (Table 2, DEM scale 1: "
        f"{paper_fit()['a']:.3g} x 1.14^{b_paper:.3f}). On `scenarios/{CAL_SPECIMEN}` "
        f"({SPECIMENS.get(CAL_SPECIMEN, '')}; its seed scatter is smaller than the factor study's specimen's, "
        "which a calibration with few seeds per evaluation needs). Corner probe (`OUTDIR/study/corners.toml`, "
        f"{CAL_SEEDS} seeds, default profile), each candidate at one end of its range, the baseline at the other:")
    add("")
    add("| parameter | baseline value | corner | lambda_t_paper_t1 at the corner | creep strain | failures | brackets the target |")
    add("| --- | --- | --- | --- | --- | --- | --- |")
    base_vals = {"crack.n": "25", "crack.threshold_Pa_sqrt_m": "1.5e5 (0.3 K_c)", "crack.A": "0.1"}
    corner_rows = []
    bm = num(cal_base.get("lambda_t_paper_t1_mean")) if cal_base else None
    for key, corner, lo, hi in CANDIDATES:
        g = corners.get(key)
        m = num(g.get("lambda_t_paper_t1_mean")) if g else None
        br = "yes" if (m is not None and bm is not None and (m - target) * (bm - target) <= 0) else ("no" if m is not None else "not run")
        add(f"| `{key}` | {base_vals.get(key, '')} | {corner:g} | {ms(g, 'lambda_t_paper_t1')} | {ms(g, 'creep_strain')} | "
            f"{ms(g, 'failures')} | {br} |")
        corner_rows.append({"parameter": key, "corner": corner, "lambda_t_paper_t1_mean": m or "",
                            "lambda_t_paper_t1_sd": g.get("lambda_t_paper_t1_sd", "") if g else "",
                            "count": g.get("lambda_t_paper_t1_count", "") if g else "", "brackets": br})
    add(f"| (baseline) | | | {ms(cal_base, 'lambda_t_paper_t1')} | {ms(cal_base, 'creep_strain')} | {ms(cal_base, 'failures')} | |")
    add("")
    write_csv(csvdir / "calibration_corners.csv", corner_rows)
    cal = calibration_result()
    if cal:
        par = cal["parameters"][0]
        tgt = cal["targets"][0]
        add(f"Calibrated `{par['key']}` in [{par['min']:g}, {par['max']:g}] (`rockcreep calibrate`, {CAL_SEEDS} seeds "
            f"per evaluation, `OUTDIR/study/calibration.toml`): fitted {par['fitted']:.4g}"
            + (f" ± {par['se']:.2g} (the calibration's standard error over the local slope)" if par.get("se") else "") +
            f"; lambda_t_paper_t1 there {fmt(tgt['achieved'])} ± {fmt(tgt.get('achieved_sd'))} (sd, n = {tgt['count']}; "
            f"se {fmt(tgt['achieved_se'])}), met: {tgt['met']}, converged: {cal.get('converged')} "
            f"({cal.get('stop_reason')}), {len(cal.get('evaluations', []))} evaluations. "
            "A target is met within one standard error of the seed mean: with this seed scatter that is loose.")
        add("")
        add("| evaluation | " + par["key"] + " | lambda_t_paper_t1 mean | se | seeds |")
        add("| --- | --- | --- | --- | --- |")
        ev_rows = []
        for e in cal.get("evaluations", []):
            x = e["parameters"][par["key"]] if isinstance(e["parameters"], dict) else e["parameters"][0]
            resp = e["responses"]
            r0 = resp[tgt["quantity"]] if isinstance(resp, dict) else resp[0]
            add(f"| {e['index']} | {x:.4g} | {fmt(r0.get('mean'))} | {fmt(r0.get('se'))} | {r0.get('count')} |")
            ev_rows.append({"evaluation": e["index"], par["key"]: x, "mean": r0.get("mean"), "se": r0.get("se"),
                            "count": r0.get("count")})
        add("")
        write_csv(csvdir / "calibration_evaluations.csv", ev_rows)
        pg = read_csv(OUT / "prediction" / "sweep_groups.csv")
        pf = read_csv(OUT / "prediction" / "sweep_fits.csv")
        if pg:
            shutil.copy(OUT / "prediction" / "sweep_groups.csv", csvdir / "prediction_groups.csv")
            if pf:
                shutil.copy(OUT / "prediction" / "sweep_fits.csv", csvdir / "prediction_fits.csv")
            fitted = float(f"{par['fitted']:.3g}")
            add(f"Prediction with `{par['key']}` = {fitted:g} (default profile, {PRED_SEEDS} seeds per stress, "
                "`OUTDIR/study/prediction.toml`) against Table 2 DEM scale 1:")
            add("")
            add("| stress (MPa) | lambda_t_paper_t1 | lambda_t (Eq. 14) | lambda_t_fitted_window | paper (Table 2) | ours / paper (paper_t1 mean) | creep strain | failures |")
            add("| --- | --- | --- | --- | --- | --- | --- | --- |")
            for g in pg:
                s = num(g["test.stress_Pa"])
                pl = paper_lambda(s)
                m = num(g.get("lambda_t_paper_t1_mean"))
                add(f"| {s / 1e6:.2f} | {ms(g, 'lambda_t_paper_t1')} | {ms(g, 'lambda_t')} | {ms(g, 'lambda_t_fitted_window')} | "
                    f"{fmt(pl)} | {fmt(m / pl if m else None)} | {ms(g, 'creep_strain')} | {ms(g, 'failures')} |")
            add("")
            if pf:
                f = pf[0]
                add(f"Eq. 15 fit of the prediction (lambda_t, Eq. 14, seed means weighted): {fit_text(f)}; "
                    f"the paper: a = {paper_fit()['a']:.3g}, b = {b_paper:.2f}, R^2 = {paper_fit()['r2']:.2f}.")
                add("")
    else:
        add("No calibration ran: no candidate's corner brackets the target (see the table).")
        add("")

    # ---- 4 crushing
    add("## 4. Crushing statistics (Figs. 6-8)")
    add("")
    cg = read_csv(OUT / "crush_grid" / "sweep_groups.csv")
    if cg:
        shutil.copy(OUT / "crush_grid" / "sweep_groups.csv", csvdir / "crush_grid_groups.csv")
    add(f"`scenarios/single_particle_crush.toml` (shape c, D = 18 mm, 30 particles per batch, random orientation), "
        f"{CRUSH_SEEDS} batches (seeds) per point; sigma_0 and m by Eq. 12 with the plate distance (the paper's d) "
        "and with the rigid gap. The paper prints these only as curves (Figs. 6, 7): sigma_0 \"decreases obviously "
        "with the increase in A, while s has very little effects\"; m \"will increase with the increase in A and "
        "decrease in s\"; m = 5.7 at A = 0.5, s = 0.1 (Fig. 7 and the size series, Fig. 8), and 3.7 for the creep "
        "parameters (A = 0.1, s = 0.05).")
    add("")
    add("| A | s | sigma_0 plate (MPa) | m plate | sigma_0 rigid gap (MPa) | m rigid gap | paper m |")
    add("| --- | --- | --- | --- | --- | --- | --- |")
    crush_m = {}
    for e in pap.get("crushing", []):
        crush_m[(e["A"], e["s"])] = e["weibull_m"]

    def mpa(g, key):
        m, sd = num(g.get(f"{key}_mean")), num(g.get(f"{key}_sd"))
        return f"{m / 1e6:.1f} ± {sd / 1e6:.1f}" if m is not None and sd is not None else "n/a"

    def grid_tables(groups, what):
        for g in groups:
            a, s = num(g["crack.A"]), num(g["crack.s"])
            add(f"| {a:g} | {s:g} | {mpa(g, 'weibull_sigma0_plate_distance_Pa')} | {ms(g, 'weibull_m_plate_distance')} | "
                f"{mpa(g, 'weibull_sigma0_Pa')} | {ms(g, 'weibull_m')} | {crush_m.get((a, s), '')} |")
        add("")
        t = crush_trends(groups)
        if t:
            add(f"Trends over {what} (least-squares slopes of the seed means, per unit of A or s, averaged over the "
                "other parameter's values):")
            add("")
            add("| quantity | d/dA | d/ds | paper |")
            add("| --- | --- | --- | --- |")
            for q, label, paper_txt in [("weibull_sigma0_plate_distance_Pa", "sigma_0 plate (MPa)", "d/dA < 0, d/ds ~ 0"),
                                        ("weibull_sigma0_Pa", "sigma_0 rigid (MPa)", "d/dA < 0, d/ds ~ 0"),
                                        ("weibull_m_plate_distance", "m plate", "d/dA > 0, d/ds < 0"),
                                        ("weibull_m", "m rigid", "d/dA > 0, d/ds < 0")]:
                ta, ts = t[q]
                sc = 1e-6 if "sigma0" in q else 1
                add(f"| {label} | {ta * sc:+.3g} | {ts * sc:+.3g} | {paper_txt} |")
            add("")
        return t

    trends = grid_tables(cg, "the grid")
    fixed = read_csv(OUT / "crush_fixed" / "sweep_groups.csv")
    if fixed:
        shutil.copy(OUT / "crush_fixed" / "sweep_groups.csv", csvdir / "crush_fixed_groups.csv")
        add("One resting angle (`OUTDIR/study/crush_fixed.toml`: the same grid with `particle.random_orientation = "
            "false`, every particle at 0 deg, so only the virtual cracks differ between the 30 particles of a batch):")
        add("")
        add("| A | s | sigma_0 plate (MPa) | m plate | sigma_0 rigid gap (MPa) | m rigid gap | paper m |")
        add("| --- | --- | --- | --- | --- | --- | --- |")
        grid_tables(fixed, "the grid at one resting angle")
    angles = read_csv(OUT / "crush_angles" / "sweep_groups.csv")
    if angles:
        shutil.copy(OUT / "crush_angles" / "sweep_groups.csv", csvdir / "crush_angles_groups.csv")
        add("Resting angle series (`OUTDIR/study/crush_angles.toml`: A 0.5, s 0.1, every particle of a batch at the "
            "same angle):")
        add("")
        add("| angle (deg) | sigma_0 plate (MPa) | m plate | sigma_0 rigid gap (MPa) | m rigid gap |")
        add("| --- | --- | --- | --- | --- |")
        for g in angles:
            add(f"| {num(g['particle.orientation_deg']):g} | {mpa(g, 'weibull_sigma0_plate_distance_Pa')} | "
                f"{ms(g, 'weibull_m_plate_distance')} | {mpa(g, 'weibull_sigma0_Pa')} | {ms(g, 'weibull_m')} |")
        add("")
    refined = read_csv(OUT / "crush_refined" / "sweep_groups.csv")
    if refined:
        shutil.copy(OUT / "crush_refined" / "sweep_groups.csv", csvdir / "crush_refined_groups.csv")
        add("Resolution (`OUTDIR/study/crush_refined.toml`: the same grid with `particle.refinement` k = "
            + ", ".join(str(k) for k in CRUSH_REFINEMENTS) + ", cells k times smaller at the same D and outline, "
            "about k^2 times the cells; the virtual cracks keep their length, l = alpha D). "
            "Means ± sd over the seeds, with k = 1 from the grid above:")
        add("")
        add("| k | cells (shape c) | A | s | sigma_0 plate (MPa) | m plate | sigma_0 rigid gap (MPa) | m rigid gap |")
        add("| --- | --- | --- | --- | --- | --- | --- | --- |")
        by_k = {1: cg}
        for k in CRUSH_REFINEMENTS:
            by_k[k] = [g for g in refined if num(g.get("particle.refinement")) == k]
        cells_c = {1: 37}
        for k in CRUSH_REFINEMENTS:
            run = next(iter(sorted((OUT / "crush_refined").glob(f"*refinement-{k}_*/crush_results.csv"))), None)
            rows_ = read_csv(run) if run else []
            cells_c[k] = rows_[0].get("cells", "") if rows_ and "cells" in rows_[0] else ""
        for k, gs in by_k.items():
            for g in gs:
                if num(g["crack.s"]) != 0.1 and num(g["crack.A"]) not in (0.1, 0.5):
                    continue  # the A series at s 0.1 and the s series at A 0.1 and 0.5
                add(f"| {k} | {cells_c.get(k, '')} | {num(g['crack.A']):g} | {num(g['crack.s']):g} | "
                    f"{mpa(g, 'weibull_sigma0_plate_distance_Pa')} | {ms(g, 'weibull_m_plate_distance')} | "
                    f"{mpa(g, 'weibull_sigma0_Pa')} | {ms(g, 'weibull_m')} |")
        add("")
        add("Trends by resolution (as above, per unit of A or s):")
        add("")
        add("| k | d sigma_0 plate / dA (MPa) | d m plate / dA | d m plate / ds | d m rigid / dA | d m rigid / ds | "
            "m plate at A 0.5, s 0.1 |")
        add("| --- | --- | --- | --- | --- | --- | --- |")
        for k, gs in by_k.items():
            t = crush_trends(gs)
            if not t:
                continue
            ref = next((g for g in gs if num(g["crack.A"]) == 0.5 and num(g["crack.s"]) == 0.1), None)
            add(f"| {k} | {t['weibull_sigma0_plate_distance_Pa'][0] * 1e-6:+.3g} | "
                f"{t['weibull_m_plate_distance'][0]:+.3g} | {t['weibull_m_plate_distance'][1]:+.3g} | "
                f"{t['weibull_m'][0]:+.3g} | {t['weibull_m'][1]:+.3g} | {ms(ref, 'weibull_m_plate_distance')} |")
        add("")
    # size series
    size_rows = []
    for m in sorted((OUT / "crush_size").glob("*/weibull.json")):
        w = json.loads(m.read_text())
        se = w.get("size_effect", {})
        seed = re.search(r"seed-(\d+)", m.parent.name)
        for d in w.get("by_diameter", []):
            size_rows.append({"seed": seed.group(1) if seed else "", "diameter_m": d["diameter_m"],
                              "sigma0_Pa": d.get("sigma0_Pa"), "m": d.get("m"),
                              "sigma0_plate_Pa": d.get("plate_distance", {}).get("sigma0_Pa"),
                              "m_plate": d.get("plate_distance", {}).get("m"),
                              "size_slope": se.get("slope"), "implied_m_3d": se.get("implied_m_3d"),
                              "implied_m_2d": se.get("implied_m_2d")})
    write_csv(csvdir / "crush_size.csv", size_rows)
    if size_rows:
        add(f"Size series (`scenarios/single_particle_size_series.toml`: shape c, A 0.5, s 0.1, D = 9, 18, 36, 72 mm, "
            f"{CRUSH_SEEDS} seeds), mean ± sd over seeds:")
        add("")
        add("| D (mm) | sigma_0 rigid (MPa) | m rigid | sigma_0 plate (MPa) | m plate |")
        add("| --- | --- | --- | --- | --- |")
        for d in sorted({r["diameter_m"] for r in size_rows}):
            rs = [r for r in size_rows if r["diameter_m"] == d]
            add(f"| {d * 1e3:g} | {msl([r['sigma0_Pa'] for r in rs], 1e-6)} | {msl([r['m'] for r in rs])} | "
                f"{msl([r['sigma0_plate_Pa'] for r in rs], 1e-6)} | {msl([r['m_plate'] for r in rs])} |")
        add("")
        seeds = {}
        for r in size_rows:
            seeds[r["seed"]] = r
        add(f"Slope of ln sigma (peak, rigid gap) on ln d over all particles of a series: "
            f"{msl([r['size_slope'] for r in seeds.values()])}; implied m = -3/slope "
            f"{msl([r['implied_m_3d'] for r in seeds.values()])}, -2/slope {msl([r['implied_m_2d'] for r in seeds.values()])}; "
            "the paper: a linear decrease of ln sigma with ln d giving m = 5.7 (Fig. 8); self-similar (no size "
            "effect beyond Eq. 12) would be slope -0.5.")
        add("")

    # ---- 5 disagreements
    add("## 5. Disagreements with the paper and their causes, as far as these runs measure them")
    add("")
    blocks = []
    for para in disagreements(groups, base, fits, corners, cal, cg, trends, size_rows, d_max):
        if para.startswith("\x00") and blocks:
            blocks[-1] += "\n" + para[1:]
        else:
            blocks.append(para.lstrip("\x00"))
    for block in blocks:
        add(block)
        add("")
    text = "\n".join(L).rstrip() + "\n"
    (docs / "validation.md").write_text(text)
    from report_sections import splice_all  # sections 6 and 7 come from their own studies
    splice_all(docs)
    (OUT / "validation.md").write_text((docs / "validation.md").read_text())
    print(f"wrote {docs / 'validation.md'}")


def msl(values, scale=1.0):
    v = [float(x) * scale for x in values if x is not None and num(x) is not None]
    if not v:
        return "n/a"
    m = sum(v) / len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return f"{m:.3g} ± {sd:.2g} ({len(v)})"


def slope(xs, ys):
    n = len(xs)
    if n < 2:
        return None
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else None


def crush_trends(cg):
    if not cg:
        return None
    out = {}
    for q in ["weibull_sigma0_plate_distance_Pa", "weibull_sigma0_Pa", "weibull_m_plate_distance", "weibull_m"]:
        da, ds = [], []
        for s in CRUSH_S:
            pts = [(num(g["crack.A"]), num(g[f"{q}_mean"])) for g in cg if num(g["crack.s"]) == s and num(g[f"{q}_mean"]) is not None]
            v = slope([p[0] for p in pts], [p[1] for p in pts])
            if v is not None:
                da.append(v)
        for a in CRUSH_A:
            pts = [(num(g["crack.s"]), num(g[f"{q}_mean"])) for g in cg if num(g["crack.A"]) == a and num(g[f"{q}_mean"]) is not None]
            v = slope([p[0] for p in pts], [p[1] for p in pts])
            if v is not None:
                ds.append(v)
        out[q] = (sum(da) / len(da) if da else float("nan"), sum(ds) / len(ds) if ds else float("nan"))
    return out


def disagreements(groups, base, fits, corners, cal, cg, trends, size_rows, d_max):
    """Paragraphs stating each disagreement with the numbers measured above."""
    out = []
    target = target_lambda()
    b_paper = paper_fit()["b"]
    if base:
        bm = num(base["lambda_t_paper_t1_mean"])
        out.append(f"**lambda_t at 1.14 MPa is {bm / target:.1f} times the paper's** (baseline {fmt(bm)}, "
                   f"Table 2 {fmt(target)}; {SPECIMEN_SHORT}, default profile). Factors measured:")
        moved, not_moved = [], []
        for name, text, _ in FACTORS[1:]:
            r, z = ratio_z(groups.get((name, 1.14e6)), base)
            if r is None:
                continue
            if name == "elastic" and z is not None:
                z = None  # the same runs as the baseline, another strain column: not independent samples
            (moved if (z is not None and abs(z) >= 2) or (name == "elastic" and max(r, 1 / r) >= 1.5) else not_moved).append(
                f"{name} x{r:.2f} (z {z:+.1f})" if z is not None else f"{name} x{r:.2f} (the baseline's runs with the elastic strain added)")
        out.append("\x00- changes beyond 2 standard errors: " + (", ".join(moved) if moved else "none") + ".")
        out.append("\x00- within 2 standard errors of the baseline: " + (", ".join(not_moved) if not_moved else "none") +
                   ". With the seed scatter of this specimen (coefficient of variation of lambda_t about "
                   f"{(num(base['lambda_t_paper_t1_sd']) or 0) / bm:.1f} at {int(num(base['lambda_t_paper_t1_count']) or 0)} seeds) "
                   "a factor of 1.5 is about what 5 seeds can resolve; none of the listed model choices brings "
                   f"lambda_t down by the factor {bm / target:.0f} needed." if bm else "")
        if corners:
            cal_base = calibration_baseline() or base
            bc, bfl = num(cal_base.get("creep_strain_mean")), num(cal_base.get("failures_mean"))
            for key, corner, *_ in CANDIDATES:
                g = corners.get(key)
                if not g:
                    continue
                m, c, f = num(g["lambda_t_paper_t1_mean"]), num(g["creep_strain_mean"]), num(g["failures_mean"])
                e = num(g.get("end_time_s_mean"))
                out.append(f"\x00- corner `{key}` = {corner:g} ({int(num(g['lambda_t_paper_t1_count']) or 0)} seeds): "
                           f"lambda_t_paper_t1 {fmt(m)} ({fmt(m / target)} x the paper), creep strain {fmt(c)} "
                           f"(baseline {fmt(bc)}), failures {fmt(f)} (baseline {fmt(bfl)}), runs ending at "
                           f"{fmt(e)} s on average.")
            gn, gk = corners.get("crack.n"), corners.get("crack.threshold_Pa_sqrt_m")
            if gn and gk and gn.get("creep_strain_mean") == gk.get("creep_strain_mean") and \
                    gn.get("failures_mean") == gk.get("failures_mean"):
                out.append("\x00  n = 100 and K_0 = 0.35e6 (0.7 K_c) give the same strains and failures on these seeds: "
                           "with n = 100 a crack below about 0.7 K_c needs more than 1e10 s (its life scales as "
                           "(K_c/K_e)^n), so it is excluded as K_0 = 0.7 K_c excludes it; K_0's lambda_t is larger "
                           "only because with n = 25 those failures all happen within about a second, so "
                           "ln(t2/t1) is small.")
            if gn and cal_base:
                rc = num(gn["creep_strain_mean"]) / num(cal_base["creep_strain_mean"])
                rl = num(gn["lambda_t_paper_t1_mean"]) / num(cal_base["lambda_t_paper_t1_mean"])
                out.append(f"\x00  At n = 100 the creep strain is {fmt(rc)} of the baseline's and lambda_t {fmt(rl)} of it: "
                           "the target is reached by removing most of the creep (the cracks that would fail within "
                           "1e10 s), not by spreading the same strain over more e-folds of time. crack.A at its "
                           "lower bound 0.05 does not get near; Charles' law exponent n is calibrated in section 3.")
    b_base = find_fit(fits, FACTORS[0][2])
    if b_base:
        out.append(f"**b is flat**: baseline b = {float(b_base['b']):.2f} ({float(b_base['b_low']):.2f} to "
                   f"{float(b_base['b_high']):.2f}) against the paper's {b_paper:.2f} (scale 1)"
                   + (f" and Eq. 16's {eq16(d_max)[1]:.2f} at our d_max" if d_max else "") + ". "
                   + ("Other rows with a b: " + ", ".join(
                       f"{n} {float(find_fit(fits, s)['b']):.2f} ({float(find_fit(fits, s)['b_low']):.2f} to "
                       f"{float(find_fit(fits, s)['b_high']):.2f})" for n, _, s in FACTORS[1:] if find_fit(fits, s)) + "."
                      if any(find_fit(fits, s) for _, _, s in FACTORS[1:]) else ""))
        cases = read_csv(OUT / "factors" / "sweep_cases.csv")

        def per_seed(name, st, f):
            g = groups.get((name, st))
            if not g:
                return None
            v = [f(c) for c in cases if c["group"] == g["group"] and c["status"] == "complete"]
            v = [x for x in v if x is not None]
            return sum(v) / len(v) if v else None
        lo, hi = STRESSES[0], STRESSES[-1]
        cs = {st: num(groups[("baseline", st)]["creep_strain_mean"]) for st in (lo, hi) if groups.get(("baseline", st))}
        fl = {st: num(groups[("baseline", st)]["failures_mean"]) for st in (lo, hi) if groups.get(("baseline", st))}
        ef = {st: per_seed("baseline", st, lambda c: num(c["creep_strain"]) / num(c["lambda_t_paper_t1"])
                           if num(c["lambda_t_paper_t1"]) else None) for st in (lo, hi)}
        spf = {st: per_seed("baseline", st, lambda c: num(c["creep_strain"]) / num(c["failures"])
                            if num(c["failures"]) else None) for st in (lo, hi)}
        if len(cs) == 2 and all(ef.values()) and all(spf.values()):
            out.append(f"\x00From {lo / 1e6:.2f} to {hi / 1e6:.2f} MPa (baseline) the failures grow "
                       f"{fl[hi] / fl[lo]:.0f}-fold ({fmt(fl[lo])} to {fmt(fl[hi])}) but the creep strain only "
                       f"{cs[hi] / cs[lo]:.1f}-fold, because the strain per failure falls from {fmt(spf[lo])} to "
                       f"{fmt(spf[hi])}, and the e-folds ln(t2/t1) grow from {ef[lo]:.1f} to {ef[hi]:.1f}, which "
                       f"divides lambda_t further. So in the {SPECIMEN_SHORT} specimen each failure at low stress "
                       "moves the platen by a larger step, within fewer e-folds of time: that keeps lambda_t high at "
                       "low stress and b low. The 200 mm specimen's b is in section 2b.")
        if cal:
            pf = read_csv(OUT / "prediction" / "sweep_fits.csv")
            if pf:
                lo_, hi_ = float(pf[0]['b_low']), float(pf[0]['b_high'])
                out.append(f"With the calibrated `{cal['parameters'][0]['key']}` the prediction's b is "
                           f"{float(pf[0]['b']):.2f} ({lo_:.2f} to {hi_:.2f}, R^2 {float(pf[0]['r_squared']):.2f}): "
                           + ("calibrating the level at one stress does not give the paper's stress dependence."
                              if hi_ < b_paper or lo_ > b_paper else
                              ("the interval holds both 0 and the paper's b: these seeds cannot tell."
                               if lo_ < 0 < hi_ else "its interval holds the paper's b.")))
    ge = groups.get(("elastic", 1.14e6))
    if ge and base:
        ie, ce = num(ge.get("instantaneous_strain_mean")), num(ge.get("creep_strain_mean"))
        ib, cb = num(base.get("instantaneous_strain_mean")), num(base.get("creep_strain_mean"))
        neg = [c for c in read_csv(OUT / "factors" / "sweep_cases.csv")
               if c["group"] == ge["group"] and c["status"] == "complete" and (num(c["creep_strain"]) or 0) < 0]
        out.append(f"**Instantaneous against creep strain**: with the contacts' compression (soft contacts, rigid "
                   f"cells) the instantaneous strain is {fmt(ib)} and the creep strain {fmt(cb)} (ratio "
                   f"{fmt(ib / cb if cb else None)}); with the bonds' elastic part added {fmt(ie)} and {fmt(ce)} "
                   f"(ratio {fmt(ie / ce if ce else None)}). The paper has the instantaneous part much larger than "
                   "the creep part; "
                   + (f"in {len(neg)} of {int(num(ge['creep_strain_count']) or 0)} seeds the creep strain is negative "
                      "(the elastic part falls during creep by more than the rigid part grows): " if neg else "")
                   + ("its creep part is negative: the Clapeyron elastic strain falls as bonds break "
                      "(docs/numerics.md \"Elastic strain\"), not a physical creep, so lambda_t with elastic strain is not "
                      "comparable either." if ce is not None and ce < 0 else
                      "the elastic part also changes during creep (docs/numerics.md \"Elastic strain\")."))
        ps = read_csv(OUT / "paper_specimen" / "sweep_groups.csv")
        if ps and num(ps[0].get("creep_strain_mean")):
            ip, cp = num(ps[0]["instantaneous_strain_mean"]), num(ps[0]["creep_strain_mean"])
            out[-1] += (f" The paper's specimen, compacted to porosity 0.33, has it the paper's way: instantaneous "
                        f"{fmt(ip)} against creep {fmt(cp)} (ratio {fmt(ip / cp)}, section 2b): the loose packing "
                        "compacts as the load comes on.")
    if trends:
        ta, ts = trends["weibull_m_plate_distance"]
        sa, ss = trends["weibull_sigma0_plate_distance_Pa"]
        ms_ = [num(g["weibull_m_plate_distance_mean"]) for g in cg if num(g["weibull_m_plate_distance_mean"]) is not None]
        spread = []
        for a in CRUSH_A:
            vals = [(num(g["weibull_m_plate_distance_mean"]), num(g["weibull_m_plate_distance_sd"])) for g in cg if num(g["crack.A"]) == a]
            vals = [v for v in vals if v[0] is not None]
            if vals:
                spread.append((max(v[0] for v in vals) - min(v[0] for v in vals), max(v[1] or 0 for v in vals)))
        tr, trs = trends["weibull_m"]
        crush_extra = (f"\x00At fixed A, m (plate distance) varies over s by at most {max(x for x, _ in spread):.2f}, while "
                   f"its seed sd is up to {max(y for _, y in spread):.2f}: no s effect is resolved. With the rigid gap "
                   f"m is flat in A ({tr:+.3g}) and s ({trs:+.3g}) at about 2.")
        out.append(f"**Crushing**: sigma_0 falls with A ({sa / 1e6:+.3g} MPa per unit A, plate distance) "
                   f"{'as' if sa < 0 else 'unlike'} the paper, and moves by {ss / 1e6:+.3g} MPa per unit s. "
                   f"m (plate distance) ranges {min(ms_):.2f}-{max(ms_):.2f} over the grid against the paper's 5.7 "
                   f"at A 0.5, s 0.1 and 3.7 at A 0.1, s 0.05; its slope on A is {ta:+.3g}, on s {ts:+.3g} "
                   "(the paper: rising with A, falling with s)." + orientation_text())
        out.append(crush_extra)
        refined = read_csv(OUT / "crush_refined" / "sweep_groups.csv")
        if refined:
            parts = []
            for k, gs in [(1, cg)] + [(k, [g for g in refined if num(g.get("particle.refinement")) == k])
                                      for k in CRUSH_REFINEMENTS]:
                t = crush_trends(gs)
                ref = next((g for g in gs if num(g["crack.A"]) == 0.5 and num(g["crack.s"]) == 0.1), None)
                ref_s = next((g for g in gs if num(g["crack.A"]) == 0.1 and num(g["crack.s"]) == 0.05), None)
                if t and ref:
                    parts.append(f"k = {k}: m {ms(ref, 'weibull_m_plate_distance', 2)} at A 0.5, s 0.1 and "
                                 f"{ms(ref_s, 'weibull_m_plate_distance', 2)} at A 0.1, s 0.05, "
                                 f"sigma_0 {num(ref['weibull_sigma0_plate_distance_Pa_mean']) / 1e6:.0f} MPa, "
                                 f"d m/dA {t['weibull_m_plate_distance'][0]:+.2f}, d m/ds {t['weibull_m_plate_distance'][1]:+.2f}")
            out.append("\x00Resolution (plate distance): " + "; ".join(parts) + ".")
    if size_rows:
        seeds = {}
        for r in size_rows:
            seeds[r["seed"]] = r
        sl = [float(r["size_slope"]) for r in seeds.values() if r["size_slope"] is not None]
        if sl:
            m_ = sum(sl) / len(sl)
            out.append(f"**Size effect**: ln sigma (rigid gap) falls with ln d at slope {m_:.3f} (mean over seeds), "
                       f"implied m = -3/slope {-3 / m_:.1f}, close to the paper's 5.7 (Fig. 8). That agreement is "
                       "not a Weibull size effect: with crack lengths proportional to d (A and s are ratios) and "
                       "Box2D's length unit the cell radius, linear elastic fracture makes the failure stress "
                       "scale as K_c / sqrt(l), i.e. d^-0.5, whatever the scatter; -3/(-0.5) = 6. The within-size "
                       f"m of the same batches (rigid gap) is {msl([r['m'] for r in size_rows])} over all sizes, "
                       f"so the two readings of m that the paper finds equal (5.7 and 5.7) are "
                       f"{sum(float(r['m']) for r in size_rows) / len(size_rows):.1f} and {-3 / m_:.1f} here. With "
                       "the plate distance sigma_0 does not follow d^-0.5 (the contact springs, kn fixed per metre, "
                       "shorten small particles relatively more), see the table.")
    lg = large_groups()
    ps = read_csv(OUT / "paper_specimen" / "sweep_groups.csv")
    if lg and base and num(lg[0].get("lambda_t_paper_t1_mean")):
        lm = num(lg[0]["lambda_t_paper_t1_mean"])
        text = (f"**Specimen size**: on the 200 mm specimen (5-40 mm) the baseline's lambda_t_paper_t1 is {fmt(lm)} "
                f"({int(num(lg[0]['lambda_t_paper_t1_count']) or 0)} seeds), {lm / target:.1f} times the paper's "
                f"and {lm / num(base['lambda_t_paper_t1_mean']):.2f} times the {SPECIMEN_SHORT} specimen's"
                + (": the excess is not an artefact of the reduced specimen." if lm / target > 2 else "."))
        if ps and num(ps[0].get("lambda_t_paper_t1_mean")):
            pm = num(ps[0]["lambda_t_paper_t1_mean"])
            text += (f" The paper's specimen ({ms(ps[0], 'particles', 3)} clusters at porosity "
                     f"{ms(ps[0], 'preparation_porosity')}) gives {fmt(pm)}, {pm / lm:.2f} times the deposited "
                     f"specimen's and {pm / target:.1f} times the paper's.")
        out.append(text)
    pg = read_csv(OUT / "prediction" / "sweep_groups.csv")
    if cal and pg:
        parts = []
        sparse = []
        for g in pg:
            st = num(g["test.stress_Pa"])
            m = num(g.get("lambda_t_paper_t1_mean"))
            n_def, n_all = int(num(g.get("lambda_t_paper_t1_count")) or 0), int(num(g.get("complete")) or 0)
            if m:
                parts.append(f"{st / 1e6:.2f} MPa x{m / paper_lambda(st):.2f} ({n_def} of {n_all} seeds with a lambda_t)")
            if (num(g.get("failures_mean")) or 0) < 5:
                sparse.append(f"{st / 1e6:.2f} MPa ({fmt(num(g.get('failures_mean')))} failures per run)")
        out.append(f"**Calibrated prediction** (`{cal['parameters'][0]['key']}` fitted at 1.14 MPa): ours / Table 2 "
                   "by stress (lambda_t_paper_t1 means): " + ", ".join(parts) + ". From 1.14 to 1.94 MPa the "
                   "prediction is within a factor 1.6 of the paper's line where the seed means are defined"
                   if all(0.6 < num(g['lambda_t_paper_t1_mean']) / paper_lambda(num(g['test.stress_Pa'])) < 1.6
                          for g in pg if num(g['test.stress_Pa']) >= 1.14e6 and num(g.get('lambda_t_paper_t1_mean')))
                   else f"**Calibrated prediction** (`{cal['parameters'][0]['key']}` fitted at 1.14 MPa): ours / Table 2 "
                   "by stress (lambda_t_paper_t1 means): " + ", ".join(parts))
        if sparse:
            out[-1] += ("; the runs have almost no failures at " + ", ".join(sparse) + " (" +
                        "the calibrated n arrests nearly every crack), so lambda_t is undefined for most seeds or set by "
                        "one event there, and the prediction is not tested by these runs.")
        else:
            out[-1] += "."
    lbf = read_csv(OUT / "large_b" / "sweep_fits.csv")
    if lbf:
        f = lbf[0]
        out.append(f"**b on the 200 mm specimen**: {float(f['b']):.2f} ({float(f['b_low']):.2f} to "
                   f"{float(f['b_high']):.2f}, R^2 {float(f['r_squared']):.2f}), against the paper's {b_paper:.2f}"
                   + (": flat there too, with the interval below the paper's b." if float(f['b_high']) < b_paper else
                      ": the interval holds the paper's b." if float(f['b_low']) <= b_paper else
                      ": steeper than the paper's."))
        steps = creep_steps(OUT / "large_b")
        if len(steps) >= 2:
            lo, hi = steps[0], steps[-1]
            out.append(f"\x00Measured cause: from {lo['stress_MPa']:.2f} to {hi['stress_MPa']:.2f} MPa the failures per "
                       f"seed grow {hi['steps_per_seed'] / lo['steps_per_seed']:.1f}-fold ({lo['steps_per_seed']:.0f} to "
                       f"{hi['steps_per_seed']:.0f}) but the creep strain per seed "
                       f"{hi['creep_strain_per_seed'] / lo['creep_strain_per_seed']:.1f}-fold ({fmt(lo['creep_strain_per_seed'])} "
                       f"to {fmt(hi['creep_strain_per_seed'])}; "
                       + ", ".join(f"{r['stress_MPa']:.2f}: {fmt(r['creep_strain_per_seed'])}" for r in steps) +
                       f"): the median step shrinks from {fmt(lo['median_step'], 2)} to {fmt(hi['median_step'], 2)}, and at "
                       f"every stress the largest 10 % of the steps carry "
                       f"{min(r['share_top10pct'] for r in steps):.0%}-{max(r['share_top10pct'] for r in steps):.0%} of the "
                       "creep strain. The creep strain is a few large rearrangements of the packing whose size does not "
                       "grow with stress; the extra failures at higher stress add small steps. Why the paper's "
                       "rearrangements grow with stress and ours do not is not measured here.")
    growth = crack_growth(OUT / "large_b")
    if growth:
        out.append(f"**Cracks grow far past A**: at failure l/D has a median of "
                   f"{min(r['median'] for r in growth):.2f}-{max(r['median'] for r in growth):.2f} and a maximum of "
                   f"{max(r['max'] for r in growth):.2f} (drawn: median {growth[0]['drawn_median']:.3f}, at most A = 0.1), "
                   f"and {min(r['share_past_A'] for r in growth):.0%}-{max(r['share_past_A'] for r in growth):.0%} of the "
                   "subcritical failures came after the crack grew past A D (section 2b): K ~ sqrt(a) from K_e near K_0 "
                   "needs up to (K_c/K_0)^2 = 11 times the drawn length. The paper's model does the same."
                   + cap_text(groups.get(("growth_cap", 1.14e6)), base))
    out.append("**Not measured here**: the paper's creep curves (Figs. 10, 15, 21), which are not digitised, so "
               "instantaneous strain, clusters broken and B_r have no paper number to stand beside; the factors "
               "on the 200 mm specimen (only the baseline and the paper's specimen ran there).")
    return out


@functools.lru_cache(maxsize=None)  # the report and its disagreements both read it
def creep_steps(sweep_dir):
    """Per stress of a sweep: how the creep strain splits over its steps (the
    creep.csv rows after loading), over the complete seeds."""
    by_stress = {}
    for run in sorted(sweep_dir.glob("*/summary.json")):
        rows = read_csv(run.parent / "creep.csv")
        m = re.search(r"stress_Pa-(\d+)", run.parent.name)
        if not rows or not m:
            continue
        # from the end of the t = 0 cascade (the instantaneous strain) on
        start = max(i for i, r in enumerate(rows) if float(r["time_s"]) == 0.0)
        strains = [float(r["axial_strain"]) for r in rows[start:]]
        steps = [b - a for a, b in zip(strains, strains[1:])]
        by_stress.setdefault(float(m.group(1)), []).append(steps)
    out = []
    for stress, runs in sorted(by_stress.items()):
        every = sorted((x for steps in runs for x in steps), reverse=True)
        total = sum(every)
        if not every or total <= 0:
            continue
        top3 = sum(sum(sorted(steps, reverse=True)[:3]) for steps in runs)
        out.append({"stress_MPa": stress / 1e6, "seeds": len(runs), "steps_per_seed": len(every) / len(runs),
                    "creep_strain_per_seed": total / len(runs), "median_step": every[len(every) // 2],
                    "share_top3_per_seed": top3 / total,
                    "share_top10pct": sum(every[:max(1, len(every) // 10)]) / total})
    return out


@functools.lru_cache(maxsize=None)  # the report and its disagreements both read it
def crack_growth(sweep_dir, max_ratio_A=0.1):
    """Per stress of a sweep: crack length over particle diameter, l/D, at the
    subcritical failures (events.csv, specimen.json), and the share grown past A D."""
    by_stress = {}
    for run in sorted(sweep_dir.glob("*/summary.json")):
        m = re.search(r"stress_Pa-(\d+)", run.parent.name)
        if not m or not (run.parent / "specimen.json").exists():
            continue
        d = [p["diameter_m"] for p in json.loads((run.parent / "specimen.json").read_text())["particles"]]
        rows = by_stress.setdefault(float(m.group(1)), [])
        for e in read_csv(run.parent / "events.csv"):
            if e["kind"] == "subcritical":
                diameter = d[int(e["particle"])]
                rows.append((2 * float(e["drawn_half_length_m"]) / diameter, 2 * float(e["half_length_m"]) / diameter))
    out = []
    for stress, rows in sorted(by_stress.items()):
        grown = sorted(g for _, g in rows)
        if grown:
            out.append({"stress_MPa": stress / 1e6, "failures": len(rows),
                        "drawn_median": sorted(a for a, _ in rows)[len(rows) // 2], "median": grown[len(grown) // 2],
                        "p90": grown[int(0.9 * (len(grown) - 1))], "max": grown[-1],
                        "share_past_A": sum(g > max_ratio_A for g in grown) / len(grown)})
    return out


def cap_text(cap, base):
    """What the growth cap at A D did in the factor study."""
    if not cap or not base or not num(cap.get("creep_strain_mean")):
        return " A cap at A D would arrest that share of the failures; it was not run."
    return (f" With the growth capped at A D (factor `growth_cap`, {SPECIMEN_SHORT}, 1.14 MPa) the failures fall from "
            f"{fmt(num(base['failures_mean']))} to {fmt(num(cap['failures_mean']))} per run and the creep strain from "
            f"{fmt(num(base['creep_strain_mean']))} to {fmt(num(cap['creep_strain_mean']))}, and the runs end at "
            f"{fmt(num(cap.get('end_time_s_mean')))} s on average (no crack left that can fail) instead of "
            f"{fmt(num(base.get('end_time_s_mean')))} s: a cap removes most of the creep rather than adjusting it, so "
            "the growth past A is what the model's creep is made of.")


def orientation_text():
    """What one resting angle does to m (the crush_fixed grid and the angle series
    against the random-angle grid)."""
    fixed = read_csv(OUT / "crush_fixed" / "sweep_groups.csv")
    grid = read_csv(OUT / "crush_grid" / "sweep_groups.csv")
    angles = read_csv(OUT / "crush_angles" / "sweep_groups.csv")

    def at(groups, a, s_):
        return next((g for g in groups if num(g["crack.A"]) == a and num(g["crack.s"]) == s_), None)
    f, r = at(fixed, 0.5, 0.1), at(grid, 0.5, 0.1)
    if not f or not r:
        return " Why m is low is not measured here."
    t = crush_trends(fixed)
    text = (f" **Why m is low: the resting angle.** With every particle at 0 deg, m at A 0.5, s 0.1 is "
            f"{ms(f, 'weibull_m_plate_distance', 2)} (plate distance) and {ms(f, 'weibull_m', 2)} (rigid gap), "
            f"against {ms(r, 'weibull_m_plate_distance', 2)} and {ms(r, 'weibull_m', 2)} at random angles and the "
            "paper's 5.7: where the platens load a particle scatters its strength more than its virtual cracks do. "
            f"At 0 deg m (plate distance) moves with A by {t['weibull_m_plate_distance'][0]:+.2f} per unit A and "
            f"with s by {t['weibull_m_plate_distance'][1]:+.2f} per unit s, the paper's trends (rising with A, "
            "falling with s).")
    if angles:
        text += (" At other single angles (A 0.5, s 0.1): " + ", ".join(
            f"{num(g['particle.orientation_deg']):g} deg m {fmt(num(g['weibull_m_plate_distance_mean']), 2)} (plate) / "
            f"{fmt(num(g['weibull_m_mean']), 2)} (rigid), sigma_0 {num(g['weibull_sigma0_plate_distance_Pa_mean']) / 1e6:.0f} MPa"
            for g in angles) + ". The paper does not say how its particles rest; its 5.7 lies within what "
            "particles resting alike give and far above what random angles give.")
    return text


def ctest_regex():
    return "^(" + "|".join(s.replace(".", "\\.") + ("" if "." in s else "\\.") for s in CTEST_SUITES) + ")"


def main():
    args = sys.argv[1:]
    if not args:
        print(__doc__)
        return 2
    if args[0] == "files":
        stage = args[2] if len(args) > 2 else "base"
        {"base": stage_base, "calibration": stage_calibration, "prediction": stage_prediction}[stage]()
    elif args[0] == "ctest-regex":
        print(ctest_regex())
    elif args[0] == "cases":
        cmd_cases(args[1:])
    elif args[0] == "report":
        cmd_report()
    else:
        print(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
