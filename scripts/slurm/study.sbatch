#!/usr/bin/env bash
#SBATCH --job-name=cogrec-study
#SBATCH --requeue
# One shard of a study, as one task of a Slurm job array (docs/studies.md, "Slurm"):
#
#   sbatch --array=1-N [--cpus-per-task=C] scripts/slurm/study.sbatch STUDY.yaml OUT_DIR [N]
#
# Array task I runs `cogrec study STUDY.yaml --out OUT_DIR/shard-I --shard I/N --jobs C`, with C
# the CPUs Slurm gave the task. N defaults to the array's task count, which is right only for a
# whole array 1-N: pass N when resubmitting some shards (--array=2,5). It always passes --resume
# (which starts a new shard directory too), so a requeued or resubmitted task runs only the trials
# missing from its shard's trials.jsonl.
# COGREC names the cogrec binary; by default build/bin/cogrec of the repository holding this script.
# Relative paths are taken from the submit directory (the job's working directory).
set -euo pipefail

die() {
  echo "study.sbatch: $*" >&2
  exit 2
}

[ $# -eq 2 ] || [ $# -eq 3 ] || die "usage: sbatch --array=1-N study.sbatch STUDY.yaml OUT_DIR [N]"
study=$1
out=$2
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "not an array task: submit with sbatch --array=1-N"
shard=$SLURM_ARRAY_TASK_ID

if [ $# -eq 3 ]; then
  shards=$3
elif [ "${SLURM_ARRAY_TASK_MIN:-}" = 1 ] && [ "${SLURM_ARRAY_TASK_MAX:-}" = "${SLURM_ARRAY_TASK_COUNT:-}" ]; then
  shards=$SLURM_ARRAY_TASK_COUNT
else
  die "array ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?} is not 1-N: pass N, the study's shard count"
fi
if ! [[ "$shards" =~ ^[1-9][0-9]*$ ]] || [ "$shard" -lt 1 ] || [ "$shard" -gt "$shards" ]; then
  die "shard $shard of ${shards}: need 1 <= I <= N"
fi

# Slurm runs a copy of this script from its spool directory; the original path is the job's Command.
if [ -z "${COGREC:-}" ]; then
  script=$(scontrol show job "$SLURM_JOB_ID" | sed -n 's/^ *Command=\([^ ]*\).*/\1/p' | head -n 1)
  COGREC=$(dirname "$(dirname "$(dirname "$(realpath "$script")")")")/build/bin/cogrec
fi
[ -x "$COGREC" ] || die "COGREC=$COGREC is not an executable; build it or set COGREC"

jobs=${SLURM_CPUS_PER_TASK:-${SLURM_CPUS_ON_NODE:-1}}
shard_dir=$out/shard-$shard
args=(study "$study" --out "$shard_dir" --shard "$shard/$shards" --jobs "$jobs" --resume)
echo "study.sbatch: job ${SLURM_ARRAY_JOB_ID}_${shard} on $(hostname -s): $COGREC ${args[*]}"
exec "$COGREC" "${args[@]}"
