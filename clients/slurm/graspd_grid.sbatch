#!/usr/bin/env bash
# graspd_grid.sbatch — one grid shard of an experiment's learning stage on Slurm: array task i
# scores shard i of the run's M shards of cross-validation trainings (`graspd experiment …
# --records RUN/records.jsonl --grid-shard i/M`) into RUN/grid/. graspd-slurm submits it as an
# array job after the merge; `sbatch --array=3 RUN/graspd_grid.sbatch` runs grid shard 3 again.
#SBATCH --job-name=graspd-grid
set -euo pipefail
run_dir="${GRASPD_RUN_DIR:-@GRASPD_RUN_DIR@}"  # graspd-slurm writes the run folder in
[ -f "$run_dir/run.conf" ] || { echo "$0: no run.conf in '$run_dir' (set GRASPD_RUN_DIR)" >&2; exit 2; }
# shellcheck source=/dev/null
source "$run_dir/run.conf"  # GRASPD, GRASPD_GRID_SHARDS, GRASPD_ARGS (graspd-slurm)
i="${SLURM_ARRAY_TASK_ID:?graspd_grid.sbatch runs as a Slurm array job (sbatch --array)}"
exec "$GRASPD" experiment "${GRASPD_ARGS[@]}" --threads "${SLURM_CPUS_PER_TASK:-0}" \
  --records "$run_dir/records.jsonl" --grid-shard "$i/$GRASPD_GRID_SHARDS" \
  --out-grid "$run_dir/grid/grid-$i.grid.json"
