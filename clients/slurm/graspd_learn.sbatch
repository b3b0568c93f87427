#!/usr/bin/env bash
# graspd_learn.sbatch — the last step of a graspd experiment on Slurm: the learning stage on the
# merged records into RUN/report, combining the grid shards' scores when the run has grid shards
# (and training the whole grid here when it has none). graspd-slurm submits it after the merge
# or the grid array; `sbatch RUN/graspd_learn.sbatch` runs it again by hand.
#SBATCH --job-name=graspd-learn
set -euo pipefail
run_dir="${GRASPD_RUN_DIR:-@GRASPD_RUN_DIR@}"  # graspd-slurm writes the run folder in
[ -f "$run_dir/run.conf" ] || { echo "$0: no run.conf in '$run_dir' (set GRASPD_RUN_DIR)" >&2; exit 2; }
# shellcheck source=/dev/null
source "$run_dir/run.conf"
grid=()
[ "${GRASPD_GRID_SHARDS:-0}" = 0 ] || grid=(--grid-results "$run_dir/grid")
exec "$GRASPD" experiment "${GRASPD_ARGS[@]}" --threads "${SLURM_CPUS_PER_TASK:-0}" \
  --records "$run_dir/records.jsonl" "${grid[@]}" --out "$run_dir/report"
