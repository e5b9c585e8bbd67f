#!/bin/bash
# One `antsm sweep` as a Slurm job array: each array task runs one shard of the sweep.
#
#   sbatch [--array=0-(N-1)] scripts/slurm_sweep.sbatch OUT SCENARIO [antsm sweep options...]
#   antsm sweep-merge OUT/merged OUT/shard-*          # when the array has finished
#
# Array task K of N (K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1) runs
#   $ANTSM sweep SCENARIO OPTIONS... --jobs $SLURM_CPUS_PER_TASK --shard K/N --out OUT/shard-K
# that is the runs whose index i has i mod N = K-1, so the N tasks cover the sweep between
# them. The array size is the number of shards: 4 by default (the #SBATCH lines below), any
# other with --array=0-(N-1) on the sbatch command line (it overrides #SBATCH lines); the index
# range must be contiguous (no :step), a %limit is fine. Give the sweep options (--vary, --set,
# --repeat, --plots) after SCENARIO; --shard, --out and --jobs are this script's.
#
# The merge can be a job of its own that waits for the array (afterany: a merge also reports
# the runs of a failed or cancelled task as missing):
#   jid=$(sbatch --parsable scripts/slurm_sweep.sbatch OUT SCENARIO --vary ...)
#   sbatch --dependency=afterany:$jid --wrap "antsm sweep-merge OUT/merged OUT/shard-*"
#
# Environment: ANTSM, the antsm program (default: antsm on PATH). OUT, SCENARIO and ANTSM
# must be reachable from the compute nodes (a shared file system); a relative OUT is relative
# to the job's working directory (sbatch --chdir, default the submission directory).
# Exit status: antsm's (0 ok, 4 some runs failed, 2 rejected options, 1 other errors); the
# status of `sbatch --wait` is the highest of the tasks'.
#SBATCH --job-name=antsm-sweep
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

fail() {
  echo "slurm_sweep.sbatch: $*" >&2
  exit 2
}

[[ $# -ge 2 ]] || fail "expected OUT SCENARIO [antsm sweep options...], got $# arguments"
out=$1
scenario=$2
shift 2
for arg in "$@"; do
  case $arg in
    --shard | --shard=* | --out | --out=* | --jobs | --jobs=*)
      fail "$arg: set by this script from the array task (--shard, --out) and" \
        "--cpus-per-task (--jobs); expected only the sweep's own options" ;;
  esac
done
[[ -n ${SLURM_ARRAY_TASK_ID:-} && -n ${SLURM_ARRAY_TASK_COUNT:-} ]] ||
  fail "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT not set; expected to run as a task of" \
    "a job array (sbatch --array=0-3 $0 ...)"
first=${SLURM_ARRAY_TASK_MIN:-0}
last=${SLURM_ARRAY_TASK_MAX:-$((first + SLURM_ARRAY_TASK_COUNT - 1))}
count=$SLURM_ARRAY_TASK_COUNT
((last - first + 1 == count)) ||
  fail "--array=$first-$last has $count tasks; expected a contiguous range (no :step)," \
    "one task per shard"
shard=$((SLURM_ARRAY_TASK_ID - first + 1))
antsm=${ANTSM:-antsm}

echo "slurm_sweep.sbatch: job ${SLURM_ARRAY_JOB_ID:-?} task $SLURM_ARRAY_TASK_ID on" \
  "$(hostname): shard $shard/$count of $scenario into $out/shard-$shard"
exec "$antsm" sweep "$scenario" "$@" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$shard/$count" --out "$out/shard-$shard"
