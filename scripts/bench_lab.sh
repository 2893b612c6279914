#!/usr/bin/env bash
# Times the whole simulated lab (bench/README.md, "lab.sh"): runs `scripts/lab.sh --time`
# RUNS times into fresh temporary folders and prints the median and range of the total
# and of each phase, each exercise's median wall time, and the load average before and
# after (the machine should be otherwise idle; say what it was).
#
#   scripts/bench_lab.sh [--runs N] [--jobs N] [--regenerate-only] [--bin DIR]
#
# --regenerate-only times scripts/regenerate.sh alone (no install check, no build), e.g.
# with --bin pointing at a copy of build/bin while others rebuild the shared build folder;
# with ex09's video, as lab.sh runs it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs=3
jobs=()
only_regenerate=0
bin="${DOFBOX_BUILD_DIR:-$root/build}/bin"
need() { [ $# -ge 2 ] || { echo "bench_lab.sh: $1 needs a value (see --help)" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) need "$@"; [[ "$2" =~ ^[1-9][0-9]*$ ]] || { echo "bench_lab.sh: --runs '$2' must be a positive integer" >&2; exit 2; }
            runs="$2"; shift 2 ;;
    --jobs) need "$@"; [[ "$2" =~ ^[1-9][0-9]*$ ]] || { echo "bench_lab.sh: --jobs '$2' must be a positive integer" >&2; exit 2; }
            jobs=(--jobs "$2"); shift 2 ;;
    --bin) need "$@"; bin="$2"; shift 2 ;;
    --regenerate-only) only_regenerate=1; shift ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "bench_lab.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
for ((i = 1; i <= runs; i++)); do
  out="$work/run-$i"
  s=$(date +%s.%N)
  if [ "$only_regenerate" -eq 1 ]; then
    "$root/scripts/regenerate.sh" --bin "$bin" --out "$out" --video-of 09 "${jobs[@]}" > "$work/log-$i" 2>&1
  else
    "$root/scripts/lab.sh" --time "${jobs[@]}" "$out" > "$work/log-$i" 2>&1
  fi || { echo "bench_lab.sh: run $i failed (log follows)" >&2; cat "$work/log-$i" >&2; exit 1; }
  e=$(date +%s.%N)
  echo "$i $(echo "$e - $s" | bc)" >> "$work/totals"
  printf 'run %d: %.1f s (load average %s)\n' "$i" "$(echo "$e - $s" | bc)" "$(cut -d' ' -f1-3 /proc/loadavg)"
done
/usr/bin/env python3 - "$work" "$runs" "$load_before" "$(cut -d' ' -f1-3 /proc/loadavg)" "$only_regenerate" <<'PY'
import re, statistics, sys
from pathlib import Path
work, runs, before, after, only = Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5] == "1"
totals = [float(l.split()[1]) for l in (work / "totals").read_text().splitlines()]
phases, exercises = {}, {}
for i in range(1, runs + 1):
    for line in (work / f"log-{i}").read_text().splitlines():
        m = re.match(r"  (install check|build|exercises and figures)\s+([\d.]+) s$", line)
        if m:
            phases.setdefault(m.group(1), []).append(float(m.group(2)))
    tsv = work / f"run-{i}" / "logs" / "regenerate.tsv"
    for line in tsv.read_text().splitlines()[1:]:
        name, _state, seconds, *_ = line.split("\t")
        exercises.setdefault(name, []).append(float(seconds or 0))
def fmt(v):
    return f"median {statistics.median(v):5.1f} s (min {min(v):.1f}, max {max(v):.1f})"
what = "scripts/regenerate.sh" if only else "scripts/lab.sh"
print(f"{what}, {runs} run(s): {fmt(totals)}")
for name, v in phases.items():
    print(f"  {name:<24} {fmt(v)}")
print("  each exercise (they overlap):")
for name, v in sorted(exercises.items()):
    print(f"    {name:<24} median {statistics.median(v):5.1f} s")
print(f"load average before: {before}; after: {after}")
PY
