#!/usr/bin/env bash
# Every public header of bus and lab, compiled on its own (target
# dofbox_bench_side_headers), must not have read a simulation header, MuJoCo or matio.
# $1: the target's object folder; $2: the build folder. What the compiler read comes
# from its dependency files: kept next to each object by the Makefile generator, and in
# Ninja's own log (.ninja_deps, read back with `ninja -t deps`) by Ninja.
set -euo pipefail
dir="$1"
build="${2:-}"
shopt -s nullglob
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
if [ -n "$build" ] && [ -e "$build/build.ninja" ]; then
  for o in "$dir"/bench_side/*.cpp.o; do
    ninja -C "$build" -t deps "${o#"$build"/}" > "$work/$(basename "$o").d"
  done
else
  for d in "$dir"/bench_side/*.d; do cp "$d" "$work/"; done
fi
deps=("$work"/*.d)
[ ${#deps[@]} -ge 10 ] || { echo "bench_side_includes: only ${#deps[@]} dependency files for $dir (build first)" >&2; exit 1; }
bad=0
for d in "${deps[@]}"; do
  header="$(basename "$d" .cpp.o.d).hpp"
  [ "$(grep -c 'hpp' "$d")" -gt 0 ] || { echo "bench_side_includes: $d names no header (no dependency information)" >&2; exit 1; }
  if hits=$(grep -oE '[^ ]*(dofbox/sim/|dofbox/sim_robot/|mujoco/|matio\.h)[^ ]*' "$d" | sort -u) && [ -n "$hits" ]; then
    echo "bench side header $header reads simulation or third-party-private headers:"; echo "$hits" | sed 's/^/  /'
    bad=1
  fi
done
[ $bad -eq 0 ] && echo "bench side: ${#deps[@]} public headers read no sim/, sim_robot/, MuJoCo or matio header"
exit $bad
