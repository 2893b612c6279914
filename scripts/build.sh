#!/usr/bin/env bash
# Configures and builds the toolkit into build/ (executables in build/bin/).
set -euo pipefail
case "$#:${1:-}" in
  0:) ;;
  1:-h|1:--help) sed -n '2p' "$0" | sed 's/^# //'; echo "usage: scripts/build.sh (no arguments; DOFBOX_BUILD_DIR, DOFBOX_JOBS)"; exit 0 ;;
  *) echo "build.sh: unexpected argument '$*' (usage: scripts/build.sh; DOFBOX_BUILD_DIR, DOFBOX_JOBS)" >&2; exit 2 ;;
esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DOFBOX_BUILD_DIR:-$root/build}"
jobs="${DOFBOX_JOBS:-$(nproc)}"
case "$jobs" in
  ''|*[!0-9]*|0) echo "build.sh: DOFBOX_JOBS '$jobs' is not a positive integer" >&2; exit 2 ;;
esac
# A new build folder uses Ninja: its up-to-date check takes ~0.1 s where Make's took
# ~3 s (1.7 s user + 1.7 s sys), and every lab.sh run starts with that check. A folder
# configured before keeps its generator (CMake refuses to switch one).
generator=()
if [ ! -e "$build/CMakeCache.txt" ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$jobs"
