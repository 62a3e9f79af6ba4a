#!/usr/bin/env python3
"""Kill-and-resume: a shortened small oedometer run killed with SIGKILL at a
random event, or stopped with SIGTERM, then continued with `rockcreep resume`,
gives the files of the run that was never stopped, byte for byte.

Usage: resume_test.py ROCKCREEP_BINARY [RUN OPTIONS...] (e.g. --set
numerics.profile=paper, whose velocities the checkpoint must carry).
RESUME_TEST_SEED=N repeats a draw."""
import json
import os
import pathlib
import random
import signal
import subprocess
import sys
import tempfile
import time

BINARY = sys.argv[1]
SOURCE = pathlib.Path(__file__).resolve().parent.parent
SCENARIO = SOURCE / "scenarios" / "oedometer_small.toml"
# The world made again (where checkpoints and stops can be) every few
# failures, so that a SIGTERM five failures before the end still meets one.
COMMON = ["--seed", "1", "--quiet", "--set", "test.max_events=60",
          "--set", "numerics.rebuild_after_iterations=400", *sys.argv[2:]]
COMPARED = ["creep.csv", "events.csv", "psd_initial.csv", "psd_final.csv", "psd_sieves.csv",
            "snapshots/final/fragments.csv", "snapshots/final/bonds.csv", "vtk/run.pvd",
            "vtk/final.vtp", "vtk/final_bonds.vtp"]
EXIT_INTERRUPTED = 3


def start(out, *extra):
    return subprocess.Popen([BINARY, "run", str(SCENARIO), "--out", str(out), *COMMON, *extra])


def rows(path):
    try:
        return max(path.read_bytes().count(b"\n") - 1, 0)
    except FileNotFoundError:
        return 0


def wait_for_rows(process, path, count):
    while rows(path) < count:
        if process.poll() is not None:
            sys.exit(f"FAIL: the run ended (status {process.returncode}) before {count} rows")
        time.sleep(0.02)


def manifest(out):
    return json.loads((out / "manifest.json").read_text())


def summary(out):
    value = json.loads((out / "summary.json").read_text())
    value.pop("run_time_s")  # wall times and checkpoint counts
    return value


def resume(out):
    status = subprocess.run([BINARY, "resume", str(out), "--quiet"]).returncode
    if status != 0:
        sys.exit(f"FAIL: resume of {out} exited {status}")
    if manifest(out)["status"] != "complete":
        sys.exit(f"FAIL: {out}: status {manifest(out)['status']} after resume")
    if (out / "checkpoint.bin").exists():
        sys.exit(f"FAIL: {out}: checkpoint.bin left after completion")


def same_as_reference(reference, out):
    for name in COMPARED:
        if (reference / name).read_bytes() != (out / name).read_bytes():
            sys.exit(f"FAIL: {out / name} differs from the uninterrupted run's")
    if summary(reference) != summary(out):
        sys.exit(f"FAIL: {out}/summary.json differs from the uninterrupted run's")


def main():
    seed = int(os.environ.get("RESUME_TEST_SEED", time.time_ns() % 100000))
    draw = random.Random(seed)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        reference = tmp / "reference"
        if start(reference).wait() != 0:
            sys.exit("FAIL: the uninterrupted run failed")
        events = rows(reference / "events.csv")
        assert events >= 20, events
        full_creep = (reference / "creep.csv").read_bytes()

        # SIGKILL at a random event; a checkpoint at every boundary (which
        # must not change the results either).
        killed = tmp / "killed"
        at = draw.randint(1, events - 5)
        print(f"RESUME_TEST_SEED={seed}: SIGKILL after {at} of {events} failures", flush=True)
        process = start(killed, "--set", "checkpoint.every_failures=1")
        wait_for_rows(process, killed / "events.csv", at)
        process.send_signal(signal.SIGKILL)
        process.wait()
        kept = (killed / "creep.csv").read_bytes()
        if not kept.endswith(b"\n") or not full_creep.startswith(kept):
            sys.exit("FAIL: the killed run's creep.csv is not a whole-line prefix of the full one")
        if manifest(killed)["status"] != "running":
            sys.exit("FAIL: a killed run's manifest should still say running")
        resume(killed)
        same_as_reference(reference, killed)

        # SIGTERM: a clean stop at the next boundary, checkpoint only then.
        stopped = tmp / "stopped"
        at = draw.randint(1, events - 5)
        print(f"SIGTERM after {at} failures", flush=True)
        process = start(stopped, "--set", "checkpoint.every_failures=0",
                        "--set", "checkpoint.every_minutes=0")
        wait_for_rows(process, stopped / "events.csv", at)
        if subprocess.run([BINARY, "resume", str(stopped), "--quiet"],
                          stderr=subprocess.DEVNULL).returncode != 2:
            sys.exit("FAIL: resume of a run that is still going should exit 2")
        process.send_signal(signal.SIGTERM)
        status = process.wait()
        if status != EXIT_INTERRUPTED:
            sys.exit(f"FAIL: SIGTERM: exit status {status}, expected {EXIT_INTERRUPTED}")
        record = manifest(stopped)
        if record["status"] != "interrupted" or record["interrupted"]["signal"] != "SIGTERM":
            sys.exit(f"FAIL: SIGTERM: manifest {record['status']} {record.get('interrupted')}")
        if not (stopped / "checkpoint.bin").exists():
            sys.exit("FAIL: SIGTERM: no checkpoint.bin")
        if rows(stopped / "events.csv") != record["interrupted"]["events"]:
            sys.exit("FAIL: SIGTERM: events.csv rows differ from the manifest's count")
        resume(stopped)
        same_as_reference(reference, stopped)

        # A complete run does not resume.
        if subprocess.run([BINARY, "resume", str(stopped), "--quiet"],
                          stderr=subprocess.DEVNULL).returncode != 2:
            sys.exit("FAIL: resume of a complete run should exit 2")

        # Across a humidity step: RH 0.5 (V0 / 2: the reference run's times
        # doubled) flooded to 1.0 between two subcritical failures in the
        # middle of the run, killed at a random event, before or after it.
        times = sorted({float(line.split(b",")[0]) for line in
                        (reference / "events.csv").read_bytes().splitlines()[1:]
                        if float(line.split(b",")[0]) > 0.0})
        middle = len(times) // 2
        step_s = 2.0 * (times[middle - 1] * times[middle]) ** 0.5
        wetting = ["--set", "water.relative_humidity=0.5",
                   "--set", f"water.schedule_time_s=[{step_s!r}]",
                   "--set", "water.schedule_relative_humidity=[1.0]"]
        wet_reference = tmp / "wet_reference"
        if start(wet_reference, *wetting).wait() != 0:
            sys.exit("FAIL: the uninterrupted wetting run failed")
        if b",humidity," not in (wet_reference / "creep.csv").read_bytes():
            sys.exit("FAIL: the wetting run has no humidity row")
        wet = tmp / "wet_killed"
        at = draw.randint(1, rows(wet_reference / "events.csv") - 5)
        print(f"humidity step at {step_s:.6g} s: SIGKILL after {at} failures", flush=True)
        process = start(wet, *wetting, "--set", "checkpoint.every_failures=1")
        wait_for_rows(process, wet / "events.csv", at)
        process.send_signal(signal.SIGKILL)
        process.wait()
        resume(wet)
        same_as_reference(wet_reference, wet)
    print("kill-and-resume: identical outputs")


main()
