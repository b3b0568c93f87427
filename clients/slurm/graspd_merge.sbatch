#!/usr/bin/env bash
# graspd_merge.sbatch — the last step of a graspd run on Slurm, once every shard has finished:
# merges the shards' records into RUN/records.jsonl (byte for byte the unsharded run's) and, for
# an experiment, runs its learning stage on them into RUN/report. graspd-slurm submits it with a
# dependency on the shard array; `sbatch RUN/graspd_merge.sbatch` runs it again by hand.
#SBATCH --job-name=graspd-merge
set -euo pipefail
run_dir="${GRASPD_RUN_DIR:-@GRASPD_RUN_DIR@}"  # graspd-slurm writes the run folder in
[ -f "$run_dir/run.conf" ] || { echo "$0: no run.conf in '$run_dir' (set GRASPD_RUN_DIR)" >&2; exit 2; }
# shellcheck source=/dev/null
source "$run_dir/run.conf"
"$GRASPD" merge "$run_dir/shards" --out "$run_dir/records.jsonl"
if [ "$GRASPD_COMMAND" = experiment ]; then
  "$GRASPD" experiment "${GRASPD_ARGS[@]}" --threads "${SLURM_CPUS_PER_TASK:-0}" \
    --records "$run_dir/records.jsonl" --out "$run_dir/report"
fi
