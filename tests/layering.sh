#!/usr/bin/env bash
# layering.sh SOURCE_DIR — includes only point down the layers: core ← physics ←
# server/experiment ← server (daemon, commands), proto shared by server and clients, and
# clients speak only proto. Every include of graspd's own code is project-rooted
# ("physics/objects/mesh_io.h"), so its first folder (server/experiment: its first two) names
# the layer it depends on; this test refuses an include of a layer the including one must not
# see.
set -euo pipefail
cd "$1"
allowed() {
  case $1 in
    core) echo "core" ;;
    proto) echo "proto" ;;
    physics) echo "core physics" ;;
    server/experiment) echo "core physics proto server/experiment" ;;
    server) echo "core physics proto server/experiment server" ;;
    clients) echo "proto clients" ;;
  esac
}
status=0
for layer in core proto physics server/experiment server clients; do
  ok=" $(allowed "$layer") "
  while IFS= read -r line; do
    file=${line%%:*}
    target=$(sed -n 's/.*#include "\([a-z_]*\)\/.*/\1/p' <<<"${line#*:}")
    [[ ${line#*:} == *'#include "server/experiment/'* ]] && target=server/experiment
    case $target in core | proto | physics | server/experiment | server | clients) ;; *)
      echo "layering: $file includes \"${line#*:}\", which is not project-rooted" >&2
      status=1
      continue
      ;;
    esac
    if [[ $ok != *" $target "* ]]; then
      echo "layering: $file ($layer) includes $target: ${line#*:}" >&2
      status=1
    fi
  done < <(git ls-files "$layer" | grep -E '\.(cpp|h)$' | xargs grep -H '#include "' | grep -v '#include "[^/"]*"' || true)
  # Same-folder includes without a path ("commands.h") are refused too: they hide the layer.
  if git ls-files "$layer" | grep -E '\.(cpp|h)$' | xargs grep -Hn '#include "[^/"]*"' >&2; then
    echo "layering: the includes above are not project-rooted" >&2
    status=1
  fi
done
[ "$status" = 0 ] && echo "layering: every include of core, proto, physics, server/experiment, server and clients points down"
exit "$status"
