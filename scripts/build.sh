#!/usr/bin/env bash
# Configures and builds the toolkit into build/ (executables in build/bin/).
#
#   scripts/build.sh               every target the folder is configured for
#   scripts/build.sh --for lab     only what scripts/lab.sh runs (the exercises and the
#                                  tools): a new folder is configured without the tests
#                                  and benchmarks, so GoogleTest need not be installed
#   scripts/build.sh --for tests   everything, tests and benchmarks included (check.sh)
#
# DOFBOX_BUILD_DIR sets the folder (default build/), DOFBOX_JOBS the parallelism.
set -euo pipefail
usage="usage: scripts/build.sh [--for lab|tests]; DOFBOX_BUILD_DIR, DOFBOX_JOBS"
purpose=""
case "$#:${1:-}:${2:-}" in
  0::) ;;
  2:--for:lab|2:--for:tests) purpose="$2" ;;
  2:--for:*) echo "build.sh: unknown purpose '$2' (lab or tests; $usage)" >&2; exit 2 ;;
  1:-h:|1:--help:) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "build.sh: unexpected argument '$*' ($usage)" >&2; exit 2 ;;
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
options=()
targets=()
case "$purpose" in
  # A folder configured before keeps its tests: lab.sh then builds only its programs.
  lab) [ -e "$build/CMakeCache.txt" ] || options=(-DDOFBOX_BUILD_TESTS=OFF -DDOFBOX_BUILD_BENCH=OFF)
       targets=(--target lab_programs) ;;
  tests) options=(-DDOFBOX_BUILD_TESTS=ON -DDOFBOX_BUILD_BENCH=ON) ;;
esac
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${options[@]}" >/dev/null
cmake --build "$build" -j "$jobs" "${targets[@]}"
