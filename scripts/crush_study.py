#!/usr/bin/env python3
"""Crushing parameter study: runs `rockcreep` over a grid and prints markdown tables.

    python3 scripts/crush_study.py [--rockcreep build/rockcreep] [--out runs/crush_study] [--particles 30]

Tables: sigma_0 and m of first-crack and peak strength over A x s, with random
and fixed orientation; the closed-crack options; the bond-load models; the
size series. Every number comes from the weibull.json of a run it made.
"""
import argparse
import itertools
import json
import pathlib
import subprocess
import time


def run(args, name, sets, scenario="scenarios/single_particle_crush.toml"):
    out = pathlib.Path(args.out) / name
    command = [args.rockcreep, "run", scenario, "--out", str(out), "--quiet", "--seed", str(args.seed),
               "--set", f"test.particles={args.particles}", "--set", "output.vtk=false",
               "--set", "output.curves=false"]
    for key, value in sets.items():
        command += ["--set", f"{key}={value}"]
    start = time.time()
    subprocess.run(command, check=True)
    wall = time.time() - start
    return json.loads((out / "weibull.json").read_text()), wall


def fmt_fit(fit):
    if "m" not in fit:
        return "n/a", "n/a"
    return f"{fit['sigma0_Pa'] / 1e6:.1f}", f"{fit['m']:.2f}"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--rockcreep", default="build/rockcreep")
    parser.add_argument("--out", default="runs/crush_study")
    parser.add_argument("--particles", type=int, default=30)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--fixed-orientation-deg", type=float, default=17.0)
    parser.add_argument("--only", default="", help="comma list of tables: grid,closed,load,size")
    args = parser.parse_args()
    only = set(args.only.split(",")) if args.only else {"grid", "closed", "load", "size"}

    print(f"N = {args.particles} particles per row, seed {args.seed}, shape c, D = 18 mm, "
          f"sigma_0 in MPa (first crack | peak)\n")
    if "grid" in only:
        print("| orientation | A | s | first sigma_0 | first m | peak sigma_0 | peak m | local share | uncracked |")
        print("|---|---|---|---|---|---|---|---|---|")
        for orientation, a, s in itertools.product(["random", "fixed"], [0.1, 0.3, 0.5], [0.05, 0.1, 0.2]):
            sets = {"crack.A": a, "crack.s": s}
            if orientation == "fixed":
                sets.update({"particle.random_orientation": "false",
                             "particle.orientation_deg": args.fixed_orientation_deg})
            fit, _ = run(args, f"grid_{orientation}_A{a}_s{s}", sets)
            f0, fm = fmt_fit(fit["first_crack"])
            p0, pm = fmt_fit(fit)
            ff = fit["first_failure"]
            print(f"| {orientation} | {a} | {s} | {f0} | {fm} | {p0} | {pm} | {ff['local_share']:.2f} | "
                  f"{ff['uncracked_particles']} |")
        print()
    if "closed" in only:
        print("| closed cracks | first sigma_0 | first m | peak sigma_0 | peak m | closed share of first failures | local share | uncracked |")
        print("|---|---|---|---|---|---|---|---|")
        for closed in ["dormant", "shear", "shear_friction"]:
            fit, _ = run(args, f"closed_{closed}", {"crack.closed": closed})
            f0, fm = fmt_fit(fit["first_crack"])
            p0, pm = fmt_fit(fit)
            ff = fit["first_failure"]
            print(f"| {closed} | {f0} | {fm} | {p0} | {pm} | {ff['closed_crack_share']:.2f} | "
                  f"{ff['local_share']:.2f} | {ff['uncracked_particles']} |")
        print()
    if "load" in only:
        print("| bond load | first sigma_0 | first m | peak sigma_0 | peak m | uncracked | wall s |")
        print("|---|---|---|---|---|---|---|")
        for name, sets in [("box2d", {"contact.bond_load": "box2d"}),
                           ("pair_split", {"contact.bond_load": "pair_split"}),
                           ("min_energy, rigid fragments", {"contact.bond_load": "min_energy",
                                                            "contact.fragment_compliance": "false"}),
                           ("min_energy, elastic fragments", {"contact.bond_load": "min_energy"})]:
            fit, wall = run(args, "load_" + name.replace(",", "").replace(" ", "_"), sets)
            f0, fm = fmt_fit(fit["first_crack"])
            p0, pm = fmt_fit(fit)
            print(f"| {name} | {f0} | {fm} | {p0} | {pm} | {fit['first_failure']['uncracked_particles']} | {wall:.2f} |")
        print()
    if "size" in only:
        print("| orientation | slope of ln sigma on ln d | R^2 | implied m (-3/slope) | implied m (-2/slope) |")
        print("|---|---|---|---|---|")
        for orientation in ["random", "fixed"]:
            sets = {}
            if orientation == "fixed":
                sets = {"particle.random_orientation": "false",
                        "particle.orientation_deg": args.fixed_orientation_deg}
            fit, _ = run(args, f"size_{orientation}", sets, "scenarios/single_particle_size_series.toml")
            se = fit["size_effect"]
            print(f"| {orientation} | {se['slope']:.3f} | {se['r2']:.2f} | {se['implied_m_3d']:.2f} | "
                  f"{se['implied_m_2d']:.2f} |")


if __name__ == "__main__":
    main()
