#!/usr/bin/env bash
# graspd_shard.sbatch — one shard of a graspd run on Slurm: array task i runs shard i of the
# run's N (`graspd sweep|experiment … --shard i/N`), on the task's CPUs, into the run folder's
# shards/. graspd-slurm copies this script into the run folder and submits it as an array job;
# `sbatch --array=3 RUN/graspd_shard.sbatch` runs shard 3 again alone.
#SBATCH --job-name=graspd-shard
set -euo pipefail
run_dir="${GRASPD_RUN_DIR:-@GRASPD_RUN_DIR@}"  # graspd-slurm writes the run folder in
[ -f "$run_dir/run.conf" ] || { echo "$0: no run.conf in '$run_dir' (set GRASPD_RUN_DIR)" >&2; exit 2; }
# shellcheck source=/dev/null
source "$run_dir/run.conf"  # GRASPD, GRASPD_COMMAND, GRASPD_SHARDS, GRASPD_ARGS (graspd-slurm)
i="${SLURM_ARRAY_TASK_ID:?graspd_shard.sbatch runs as a Slurm array job (sbatch --array)}"
out="$run_dir/shards/shard-$i.jsonl"
case "$GRASPD_COMMAND" in
  sweep) records=(--out "$out") ;;
  experiment) records=(--out-records "$out") ;;
  *) echo "graspd_shard.sbatch: unknown command '$GRASPD_COMMAND'" >&2; exit 2 ;;
esac
exec "$GRASPD" "$GRASPD_COMMAND" "${GRASPD_ARGS[@]}" --threads "${SLURM_CPUS_PER_TASK:-0}" \
  --shard "$i/$GRASPD_SHARDS" "${records[@]}"
