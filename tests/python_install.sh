#!/usr/bin/env bash
# python_install.sh BUILD_DIR SOURCE_DIR PYTHON — the Python client as a user installs it: pip
# installs clients/python into a fresh virtual environment (no system packages, so no NumPy:
# the standard-library path), and an example runs from outside the source tree against a live
# graspd server. Offline, as CI is, and with pip's default isolated build: the package's own
# build backend needs nothing installed, so the README's command is the command tested. The
# build leaves the checkout as it was, and the editable install (`pip install -e`) imports the
# checkout's files.
set -euo pipefail
build=$(realpath "$1") source=$(realpath "$2") python=$3
work=$(mktemp -d)
server=
cleanup() {
  if [ -n "$server" ]; then kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "python_install: $*" >&2; exit 1; }
# A user's pip configuration (find-links, indexes) is not this test's.
export PIP_CONFIG_FILE=/dev/null PIP_DISABLE_PIP_VERSION_CHECK=1
unset PIP_FIND_LINKS PIP_INDEX_URL PIP_EXTRA_INDEX_URL

"$python" -m venv "$work/venv"
pip=("$work/venv/bin/python" -m pip install --quiet --no-index)
listing() { find "$source/clients/python" -path '*/__pycache__' -prune -o -print | sort; }
before=$(listing)
"${pip[@]}" "$source/clients/python"
[ "$(listing)" = "$before" ] || fail "pip install changed clients/python: $(diff <(echo "$before") <(listing))"

"$python" -m venv "$work/editable"
"$work/editable/bin/python" -m pip install --quiet --no-index -e "$source/clients/python"
from=$(cd "$work" && "$work/editable/bin/python" -c 'import graspd; print(graspd.__file__)')
[ "$from" = "$(realpath "$source/clients/python/graspd/__init__.py")" ] ||
  fail "the editable install imports $from"
# Only graspd: the folder's tests/ and build_backend/ are not made importable beside it.
(cd "$work" && "$work/editable/bin/python" -c 'import build_backend' 2>/dev/null) &&
  fail "the editable install makes clients/python/build_backend importable"

installed=$("$work/venv/bin/python" -c 'import graspd; print(graspd.__version__)')
project=$(sed -n 's/^project(graspd VERSION \([0-9.]*\) .*/\1/p' "$source/CMakeLists.txt")
[ "$installed" = "$project" ] || fail "the client says version $installed, the project $project"
"$work/venv/bin/python" -c 'import numpy' 2>/dev/null && fail "the fresh environment has NumPy"

"$build/server/graspd" serve --data-dir "$work/data" --port 0 >"$work/server.log" 2>&1 &
server=$!
for _ in $(seq 600); do
  [ -s "$work/data/server.json" ] && break
  kill -0 "$server" 2>/dev/null || { cat "$work/server.log" >&2; fail "graspd serve exited"; }
  sleep 0.1
done
[ -s "$work/data/server.json" ] || fail "graspd serve did not start"

cd "$work"  # not the source tree: graspd must be the installed package
out=$("$work/venv/bin/python" "$source/clients/python/examples/grasp_descriptors.py" \
  --data-dir "$work/data" --points 2 --out "$work/can")
grep -q "^wrote $work/can.csv (" <<<"$out" || fail "the example wrote no CSV: $out"
rows=$(wc -l <"$work/can.csv")
[ "$rows" -gt 0 ] || fail "the example's CSV is empty"
echo "python_install: graspd-client $installed installed; grasp_descriptors.py wrote $rows rows"
