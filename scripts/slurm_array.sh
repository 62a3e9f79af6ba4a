#!/usr/bin/env bash
# One case of a rockcreep sweep per Slurm array task (case = SLURM_ARRAY_TASK_ID).
#
#   N=$(build/rockcreep sweep FILE --list | wc -l)
#   sbatch --array=0-$((N-1)) scripts/slurm_array.sh FILE DIR
#   build/rockcreep sweep FILE --out DIR --collect        # once all tasks are done
#
# The program is $ROCKCREEP (default build/rockcreep, relative to the directory
# sbatch was called from); DIR must be on a file system every node sees.
# Tasks whose case is complete already return at once, so resubmitting the
# whole array after an interruption reruns only the missing cases.
#SBATCH --job-name=rockcreep-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
file=${1:?usage: sbatch --array=0-N scripts/slurm_array.sh SWEEP_FILE OUT_DIR}
out=${2:?usage: sbatch --array=0-N scripts/slurm_array.sh SWEEP_FILE OUT_DIR}
: "${SLURM_ARRAY_TASK_ID:?not a Slurm array task (submit with sbatch --array=...)}"
exec "${ROCKCREEP:-build/rockcreep}" sweep "$file" --out "$out" --case "$SLURM_ARRAY_TASK_ID" --quiet
