#!/usr/bin/env bash
# run_fuzzer.sh FUZZER SOURCE_DIR ARTIFACT_DIR [RUNS] — one bounded fuzzing run for ctest: every
# regression input first (each must pass), then RUNS inputs (GRASPD_FUZZ_RUNS overrides it;
# default 30000) mutated
# from the seed corpus with a fixed seed, so that a run is repeatable (and capped at
# GRASPD_FUZZ_SECONDS, default 180). Longer runs: GRASPD_FUZZ_RUNS=-1 GRASPD_FUZZ_SECONDS=3600.
# New inputs go to a temporary corpus, never into the source tree; a crash leaves its input in
# ARTIFACT_DIR and the message says where to keep it.
set -euo pipefail
fuzzer=$1 source=$2 artifacts=$3 runs=${GRASPD_FUZZ_RUNS:-${4:-30000}}
name=$(basename "$fuzzer")
seeds=$source/corpus/$name regressions=$source/regressions/$name
mkdir -p "$artifacts"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
flags=(-rss_limit_mb=2048 -timeout=150 -max_len=65536 -print_final_stats=1
       -artifact_prefix="$artifacts/$name-")
if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
  if ! "$fuzzer" "${flags[@]}" "$regressions"/*; then
    echo "run_fuzzer.sh: $name fails on a kept regression input again (above)" >&2
    exit 1
  fi
fi
if ! "$fuzzer" "${flags[@]}" -seed=1 -runs="$runs" \
     -max_total_time="${GRASPD_FUZZ_SECONDS:-180}" "$work" "$seeds"; then
  echo "run_fuzzer.sh: $name failed; the input is in $artifacts/$name-*." >&2
  echo "Fix the defect and keep the input as a regression: cp it to $regressions/" >&2
  exit 1
fi
