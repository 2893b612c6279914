#!/usr/bin/env bash
# One command from a fresh Debian machine to a full set of results: installs what is
# missing, builds, and runs every exercise of the practical on the simulated bench,
# then renders the figures and writes the lab report (OUT/report/index.html, printed at
# the end; scripts/report.sh). Results land in results/ (or OUT).
#
#   scripts/lab.sh [--time] [--video] [--jobs N] [OUT]
#
# ex09 walks one gait period forwards and one back and writes its video.mp4 (the graded
# demonstration, shown in the report); --video makes every robot exercise's video
# (ex08-ex11, ex09 its full demonstration; a video costs about 1 s of wall time per
# simulated second, bench/README.md). --time prints how long each phase took
# (install check, build, exercises and figures, report) and each exercise's time.
# --jobs N: exercise processes at a time (default: the number of cores + 1; the
# exercises spend much of their time waiting for the simulated bench's
# pseudo-terminal, so one more than the cores keeps both busy; bench/README.md).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DOFBOX_BUILD_DIR:-$root/build}"
out="$root/results"
timing=0
videos=(--video-of 09)
jobs=$(( $(nproc) + 1 ))
out_given=0
while [ $# -gt 0 ]; do
  case "$1" in
    --time) timing=1; shift ;;
    --video) videos=(--video); shift ;;
    --jobs)
      [ $# -ge 2 ] || { echo "lab.sh: --jobs needs a value (see --help)" >&2; exit 2; }
      [[ "$2" =~ ^[1-9][0-9]*$ ]] || { echo "lab.sh: --jobs '$2' must be a positive integer" >&2; exit 2; }
      jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    -*) echo "lab.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *)
      [ "$out_given" -eq 0 ] || { echo "lab.sh: one results folder only ('$out' and '$1')" >&2; exit 2; }
      out="$1"; out_given=1; shift ;;
  esac
done

now() { date +%s.%N; }
t0=$(now)
"$root/scripts/install-deps.sh" --for lab
t1=$(now)
"$root/scripts/build.sh" --for lab
t2=$(now)
status=0
"$root/scripts/regenerate.sh" --bin "$build/bin" --out "$out" --jobs "$jobs" "${videos[@]}" || status=$?
t3=$(now)
# The lab report of what was just made (and of any bench runs already in the folder).
"$root/scripts/report.sh" "$out" || status=$?
t4=$(now)
if [ "$timing" -eq 1 ]; then
  echo "lab.sh timing ($(nproc) cores, $jobs exercises at a time; load average $(cut -d' ' -f1-3 /proc/loadavg)):"
  printf '  %-26s %6.1f s\n' "install check" "$(echo "$t1 - $t0" | bc)" "build" "$(echo "$t2 - $t1" | bc)" \
    "exercises and figures" "$(echo "$t3 - $t2" | bc)" "report" "$(echo "$t4 - $t3" | bc)"
  if [ -f "$out/logs/regenerate.tsv" ]; then
    # Each exercise's own wall time (they overlap: the sum exceeds the phase).
    tail -n +2 "$out/logs/regenerate.tsv" | while IFS=$'\t' read -r name state seconds _plot _seed; do
      printf '    %-24s %6.1f s  %s\n' "$name" "${seconds:-0}" "$state"
    done
  fi
  printf '  %-26s %6.1f s\n' "total" "$(echo "$t4 - $t0" | bc)"
fi
exit "$status"
