#!/usr/bin/env bash
# runtime_packages.sh PREFIX — the Debian packages that the programs and modules installed under
# PREFIX load (their shared libraries, by ldd, then the package that owns each file), one per
# line. The container image's runtime stage installs exactly these (docker/Dockerfile). Fails
# when a library belongs to no package, or cannot be found.
set -euo pipefail
prefix=${1:?usage: runtime_packages.sh PREFIX}
# ELF files only: bin/ also holds scripts (graspd-slurm).
is_elf() { [ "$(head -c 4 "$1" | od -An -c | tr -d ' ')" = '177ELF' ]; }
files=()
while read -r f; do is_elf "$f" && files+=("$f"); done \
  < <(find "$prefix/bin" "$prefix/lib" -type f \( -perm -u+x -o -name '*.so' \))
[ ${#files[@]} -gt 0 ] || { echo "runtime_packages.sh: no programs under $prefix" >&2; exit 1; }
missing=$(ldd "${files[@]}" | grep 'not found' || true)
[ -z "$missing" ] || { echo "runtime_packages.sh: unresolved libraries:$missing" >&2; exit 1; }
# dpkg records a library under the path its package shipped, which on a merged-/usr system may
# differ from ldd's (/lib vs /usr/lib) and from the symlink's target: try each spelling.
owner() {
  local real found; real=$(realpath "$1")
  for p in "$1" "$real" "/usr$1" "${1#/usr}" "/usr$real" "${real#/usr}"; do
    if found=$(dpkg-query -S "$p" 2>/dev/null); then
      echo "${found%%:*}"
      return 0
    fi
  done
  echo "runtime_packages.sh: $1 belongs to no Debian package" >&2
  return 1
}
ldd "${files[@]}" | awk '/=> \// {print $3}' | sort -u | while read -r lib; do owner "$lib"; done \
  | sort -u
