#!/usr/bin/env bash
# quickstart.sh — the paper's experiment through the server, as the design intends: starts
# `graspd serve` on a data directory (default: ./graspd-data), runs the experiment as a job with
# graspctl (its progress on a terminal), prints the question, the AUC table, the answer and where
# the report is, and stops the server. It runs the scaled configuration (2421 attempts, the data
# that can answer the question; about 40 s on 2 cores); --paper runs the paper-size one (333
# attempts, printed with its caution). Other arguments go to `graspctl experiment` (for example
# --rows dch,spin or --seed 2).
set -euo pipefail
cd "$(dirname "$0")/.."
DATA_DIR="${GRASPD_DATA_DIR:-$PWD/graspd-data}"
mkdir -p "$DATA_DIR"
build/server/graspd serve --data-dir "$DATA_DIR" --port 0 >"$DATA_DIR/quickstart-server.log" 2>&1 &
server=$!
trap 'kill -TERM $server 2>/dev/null; wait $server 2>/dev/null || true' EXIT
for _ in $(seq 600); do
  [ -f "$DATA_DIR/server.json" ] && grep -q "\"pid\": *$server\b" "$DATA_DIR/server.json" && break
  kill -0 $server 2>/dev/null || { cat "$DATA_DIR/quickstart-server.log" >&2; exit 1; }
  sleep 0.1
done
args=()
configuration=(--scaled)
for a in "$@"; do
  case "$a" in
    --paper) configuration=() ;;
    --scaled) ;;
    *) args+=("$a") ;;
  esac
done
build/clients/graspctl --data-dir "$DATA_DIR" experiment "${configuration[@]}" "${args[@]}"
