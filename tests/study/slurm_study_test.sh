#!/usr/bin/env bash
# A study run as a Slurm job array (scripts/slurm/submit-study, 3 shards) on a private single-node
# cluster merges to the same trials, trial for trial (timings aside), as a local `--jobs 2` run.
#
#   tests/study/slurm_study_test.sh COGREC SOURCE_DIR
#
# Exits 77 (skipped) without slurm-wlm and munge, or when not root (slurmd runs the jobs).
set -euo pipefail

[ $# -eq 2 ] || { echo "usage: slurm_study_test.sh COGREC SOURCE_DIR" >&2; exit 2; }
cogrec=$(realpath "$1")
src=$(realpath "$2")
study=$src/tests/study/data/tiny_study.yaml
# ctest may run without the sbin directories on PATH.
export PATH=$PATH:/usr/sbin:/sbin

for tool in munged mungekey slurmctld slurmd sbatch scontrol sinfo squeue scancel; do
  if ! command -v "$tool" >/dev/null; then
    echo "slurm_study_test: skipped: $tool not found (scripts/install-deps installs slurm-wlm and munge)"
    exit 77
  fi
done
if [ "$(id -u)" -ne 0 ]; then
  echo "slurm_study_test: skipped: a private Slurm cluster needs root (slurmd runs the jobs)"
  exit 77
fi
models=$(dirname "$(dirname "$cogrec")")/models/object_models.json
[ -s "$models" ] || { echo "slurm_study_test: no $models: build the object_models target" >&2; exit 1; }

tmp=$(mktemp -d)
# munged wants the directories above its socket searchable by all.
chmod 0711 "$tmp"
cleanup() {
  local status=$?
  if [ "$status" -ne 0 ]; then
    for log in "$tmp"/slurm/logs/*.out "$tmp"/cluster/slurmctld.log "$tmp"/cluster/slurmd.log; do
      if [ -f "$log" ]; then
        echo "--- $log"
        tail -n 20 "$log"
      fi
    done
  fi
  "$src/scripts/slurm/local-cluster" stop "$tmp/cluster" || true
  rm -rf "$tmp"
  exit "$status"
}
trap cleanup EXIT

# The jobs run where they are submitted; the study's relative paths resolve from the source root.
cd "$src"
"$src/scripts/slurm/local-cluster" start "$tmp/cluster"
# shellcheck source=/dev/null
. "$tmp/cluster/env"

"$src/scripts/slurm/submit-study" "$study" --out "$tmp/slurm" --shards 3 --cpus-per-task 1 \
  --cogrec "$cogrec" --wait
"$cogrec" study "$study" --out "$tmp/local" --jobs 2 --quiet

[ -s "$tmp/slurm/merged/summary.json" ] || { echo "slurm_study_test: the merge job wrote no report" >&2; exit 1; }

/usr/bin/python3 - "$tmp" <<'EOF'
import json
import os
import re
import sys

# The only values that differ between two runs of a study (docs/studies.md, "The directory").
TIMINGS = {"wall_time_s", "world_time_s", "capture_s", "recognition_s", "planning_s"}

tmp = sys.argv[1]
# A trial's error may name a file of its run's directory: a shard's or the local one.
RUN_DIR = re.compile(re.escape(tmp) + r"/(slurm/shard-[0-9]+|local)/")


def load(path):
    """trial index -> the trial's line, less its timings, its run's directory as DIR."""
    trials = {}
    with open(path) as f:
        for number, line in enumerate(f, 1):
            trial = {k: v for k, v in json.loads(line).items() if k not in TIMINGS}
            if trial.get("error"):
                trial["error"] = RUN_DIR.sub("DIR/", trial["error"])
            if trial["trial"] in trials:
                sys.exit(f"{path}:{number}: trial {trial['trial']} twice")
            trials[trial["trial"]] = trial
    return trials


def study_json(run):
    with open(os.path.join(tmp, run, "study.json")) as f:
        return json.load(f)


study = study_json("local")
if study_json("slurm/merged") != study:
    sys.exit("the merged study.json differs from the local run's")
slurm = load(os.path.join(tmp, "slurm/merged/trials.jsonl"))
local = load(os.path.join(tmp, "local/trials.jsonl"))
if len(local) != study["trials"]:
    sys.exit(f"the local run has {len(local)} of the study's {study['trials']} trials")
if slurm.keys() != local.keys():
    sys.exit(f"trials only in the Slurm run: {sorted(slurm.keys() - local.keys())}; "
             f"only in the local run: {sorted(local.keys() - slurm.keys())}")
differ = [t for t in sorted(local) if slurm[t] != local[t]]
for t in differ[:5]:
    keys = sorted(k for k in local[t].keys() | slurm[t].keys() if slurm[t].get(k) != local[t].get(k))
    print(f"trial {t}: " + "; ".join(f"{k}: slurm {slurm[t].get(k)!r}, local {local[t].get(k)!r}"
                                     for k in keys))
if differ:
    sys.exit(f"{len(differ)} of {len(local)} trials differ")
print(f"slurm_study_test: {len(local)} trials, the same in the Slurm and the local run")
EOF
