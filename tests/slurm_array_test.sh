#!/usr/bin/env bash
# A sweep run as a Slurm job array on a real one-node cluster on localhost
# (Debian's slurm-wlm and munge, started here and stopped afterwards), collected,
# and compared with the same sweep run with --jobs 2: identical tables (but the
# wall times) and identical per-case results.
#
#   tests/slurm_array_test.sh ROCKCREEP_BINARY SOURCE_DIR
#
# Exit status 77 (ctest SKIP_RETURN_CODE) when not root or Slurm/munge are not
# installed (scripts/install-deps.sh installs them).
set -euo pipefail
bin=$(realpath "${1:?usage: slurm_array_test.sh ROCKCREEP_BINARY SOURCE_DIR}")
src=$(realpath "${2:?usage: slurm_array_test.sh ROCKCREEP_BINARY SOURCE_DIR}")

skip() {
  echo "SKIP: $*"
  exit 77
}
[ "$(id -u)" -eq 0 ] || skip "needs root (runs slurmctld, slurmd and munged)"
for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol; do
  command -v "$tool" >/dev/null || skip "$tool not installed (scripts/install-deps.sh)"
done

tmp=$(mktemp -d /tmp/rockcreep_slurm.XXXXXX)
chmod 755 "$tmp"
pids=()
cleanup() {
  status=$?
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ "$status" -ne 0 ] && [ "$status" -ne 77 ]; then
    for log in "$tmp"/*.log; do
      [ -f "$log" ] && { echo "== $log"; tail -n 30 "$log"; }
    done
  fi
  rm -rf "$tmp"
  exit "$status"
}
trap cleanup EXIT

# munge: a fresh key and its own socket.
mkdir -m 700 "$tmp/munge"
mungekey --create --keyfile="$tmp/munge/munge.key"
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  --log-file="$tmp/munged.log" >>"$tmp/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$tmp/munge/munge.socket" ] && break; sleep 0.1; done
[ -S "$tmp/munge/munge.socket" ] || { echo "munged did not start"; exit 1; }

# Slurm: one node (this machine, its CPUs), no cgroups, no accounting, ports of its own.
mkdir -p "$tmp/state" "$tmp/spool"
cat >"$tmp/slurm.conf" <<EOF
ClusterName=rockcreeptest
SlurmctldHost=localhost
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
NodeName=localhost CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" >>"$tmp/slurmctld.log" 2>&1 &
pids+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" >>"$tmp/slurmd.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  state=$(sinfo -h -n localhost -o %T 2>/dev/null || true)
  [ "$state" = "idle" ] && break
  sleep 0.2
done
[ "$state" = "idle" ] || { echo "the node did not come up (state '$state')"; exit 1; }

# A tiny sweep: two crack ratios x two seeds of a two-particle crushing test.
cat >"$tmp/sweep.toml" <<EOF
scenario = "$src/scenarios/single_particle_crush.toml"
seeds = 2
[set]
test.particles = 2
output.vtk = false
[vary]
crack.A = [0.3, 0.5]
EOF
cases=$("$bin" sweep "$tmp/sweep.toml" --list | wc -l)
[ "$cases" -eq 4 ] || { echo "expected 4 cases, got $cases"; exit 1; }

cd "$tmp"
ROCKCREEP="$bin" timeout 300 sbatch --wait --quiet --array=0-$((cases - 1)) \
  --output="$tmp/array_%a.log" "$src/scripts/slurm_array.sh" "$tmp/sweep.toml" "$tmp/slurm"
"$bin" sweep "$tmp/sweep.toml" --out "$tmp/slurm" --collect >/dev/null
"$bin" sweep "$tmp/sweep.toml" --out "$tmp/local" --jobs 2 --quiet
"$bin" sweep "$tmp/sweep.toml" --out "$tmp/local" --collect >/dev/null

# The tables without the wall-time and peak-memory columns (the machine's, not
# the run's), and every case's results, identical.
/usr/bin/python3 - "$tmp/slurm" "$tmp/local" <<'PY'
import csv, sys
def table(path):
    rows = list(csv.reader(open(path)))
    keep = [i for i, name in enumerate(rows[0])
            if not name.startswith(("wall_time_s", "peak_memory_bytes"))]
    return [[row[i] for i in keep] for row in rows]
for name in ("sweep_cases.csv", "sweep_groups.csv"):
    a, b = table(f"{sys.argv[1]}/{name}"), table(f"{sys.argv[2]}/{name}")
    if a != b:
        sys.exit(f"{name} differs between the Slurm array and --jobs 2:\n{a}\n{b}")
    status = a[0].index("status") if "status" in a[0] else None
    if status is not None and any(row[status] != "complete" for row in a[1:]):
        sys.exit(f"{name}: not every case is complete: {a}")
    if len(a) < 2:
        sys.exit(f"{name}: no rows")
PY
for dir in "$tmp"/slurm/*/; do
  name=$(basename "$dir")
  cmp "$dir/crush_results.csv" "$tmp/local/$name/crush_results.csv"
done
echo "slurm array: $cases cases, collected tables identical to --jobs 2"
