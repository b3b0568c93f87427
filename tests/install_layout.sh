#!/usr/bin/env bash
# install_layout.sh BUILD_DIR SOURCE_DIR — `cmake --install` into a temporary prefix gives the
# layout the container image copies (docker/Dockerfile): the programs in bin/, the PCL baselines
# module in lib/graspd/, the stock models with their licences in share/graspd/data/. The
# installed graspd must take its models and its PCL module from the prefix (not from this
# build tree), and docker/runtime_packages.sh must name the packages the programs load.
set -euo pipefail
build=$(realpath "$1") source=$(realpath "$2")
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/graspd bin/graspctl bin/graspd-load bin/graspd-slurm lib/graspd/libgraspd_pcl.so \
  share/graspd/slurm/graspd_shard.sbatch share/graspd/slurm/graspd_merge.sbatch \
  share/graspd/slurm/graspd_grid.sbatch share/graspd/slurm/graspd_learn.sbatch \
  share/graspd/data/objects/SOURCES.md share/graspd/data/objects/LICENSE.osrf_gazebo_models \
  share/graspd/data/objects/cordless_drill/model.sdf; do
  [ -e "$prefix/$f" ] || { echo "not installed: $f" >&2; exit 1; }
done

# The installed graspd-slurm finds its job scripts in the prefix and the graspd on PATH.
submitted=$(PATH="$prefix/bin:$PATH" "$prefix/bin/graspd-slurm" --dry-run --shards 2 \
  --dir "$prefix/run" -- sweep --paper)
grep -q -- "--array 0-1 .*$prefix/run/graspd_shard.sbatch" <<<"$submitted" \
  || { echo "the installed graspd-slurm does not write a run: $submitted" >&2; exit 1; }
grep -q "^GRASPD=$prefix/bin/graspd$" "$prefix/run/run.conf" \
  || { echo "the installed graspd-slurm does not run the installed graspd" >&2; exit 1; }

# The stock models: the installed copy is the default of --objects-dir.
"$prefix/bin/graspd" serve --help | grep -q -- "$prefix/share/graspd/data/objects" \
  || { echo "the installed graspd does not default to its installed models" >&2; exit 1; }

# The PCL module: the dynamic loader's own log says which file a SHOT descriptor loaded.
loaded=$(cd "$prefix" && LD_DEBUG=files "$prefix/bin/graspd" describe \
  "$source/data/clouds/milk.pcd" --method shot --index 0 --out "$prefix/shot.csv" 2>&1 \
  | grep -o 'file=[^ ]*libgraspd_pcl.so' | head -1 || true)
[ "$loaded" = "file=$prefix/lib/graspd/libgraspd_pcl.so" ] \
  || { echo "the installed graspd loaded '${loaded:-no PCL module}'" >&2; exit 1; }
[ -s "$prefix/shot.csv" ] || { echo "no SHOT descriptor written" >&2; exit 1; }

# The Python module, imported from the prefix, loads the prefix's PCL module for SHOT too.
if [ -n "${GRASPD_PYTHON:-}" ]; then
  module=$(ls "$prefix"/lib/graspd/python/graspd_engine*.so 2>/dev/null | head -1)
  [ -n "$module" ] || { echo "not installed: lib/graspd/python/graspd_engine*.so" >&2; exit 1; }
  loaded=$(cd "$prefix" && LD_DEBUG=files PYTHONPATH="$prefix/lib/graspd/python" "$GRASPD_PYTHON" \
    -c "import graspd_engine as e; p, n = e.read_cloud('$source/data/clouds/milk.pcd'); \
print(e.descriptors(p, indices=[0], method='shot')[1][0])" 2>&1 \
    | grep -o 'file=[^ ]*libgraspd_pcl.so' | head -1 || true)
  [ "$loaded" = "file=$prefix/lib/graspd/libgraspd_pcl.so" ] \
    || { echo "the installed graspd_engine loaded '${loaded:-no PCL module}'" >&2; exit 1; }
fi

# The runtime package list: the libraries that matter are in it, and each is installed here.
packages=$("$source/docker/runtime_packages.sh" "$prefix")
for p in libpcl-features libbullet libassimp libsqlite3 libspdlog libsvm libgomp; do
  grep -q "^$p" <<<"$packages" || { echo "runtime_packages.sh misses $p*" >&2; exit 1; }
done
dpkg-query -W $packages >/dev/null
echo "install layout ok; $(wc -l <<<"$packages") runtime packages"
