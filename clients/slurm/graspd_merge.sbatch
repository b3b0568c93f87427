#!/usr/bin/env bash
# graspd_merge.sbatch — once every shard of a graspd run on Slurm has finished: merges the
# shards' records into RUN/records.jsonl (byte for byte the unsharded run's). graspd-slurm
# submits it with a dependency on the shard array; `sbatch RUN/graspd_merge.sbatch` runs it again
# by hand.
#SBATCH --job-name=graspd-merge
set -euo pipefail
run_dir="${GRASPD_RUN_DIR:-@GRASPD_RUN_DIR@}"  # graspd-slurm writes the run folder in
[ -f "$run_dir/run.conf" ] || { echo "$0: no run.conf in '$run_dir' (set GRASPD_RUN_DIR)" >&2; exit 2; }
# shellcheck source=/dev/null
source "$run_dir/run.conf"
exec "$GRASPD" merge "$run_dir/shards" --out "$run_dir/records.jsonl"
