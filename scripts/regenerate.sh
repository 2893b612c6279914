#!/usr/bin/env bash
# Regenerates the result folders of the simulated bench: every exercise program in
# build/bin (ex01 ... ex11) with its figures. For a teaching assistant: --kits N makes N
# kits (one seed each, e.g. one per student group) under OUT/kit-01 ... OUT/kit-NN.
#
#   scripts/regenerate.sh [--bin DIR] [--out DIR] [--kits N] [--seed S] [--jobs N]
#                         [--quick] [--no-plots] [--video] [--only NN,..] [--print-jobs | --table]
#
# --jobs N exercise processes at a time (default: the number of cores); independent
# kits run concurrently, and so do a kit's independent exercises (only the results
# chain ex01 -> ex04 -> ex05 -> ex06 is ordered). Progress: a refreshed line on a
# terminal, else one line per finished exercise; at the end a table of ok / suspect /
# failed per kit and exercise. --print-jobs prints one self-contained command per kit
# (for GNU parallel --sshlogin or a batch job array); --table prints the table of kits
# already regenerated into OUT. --only 01 reruns ex01 and what reads it (ex04-ex06);
# ex04-ex06 always read the simulated run just written (--from simulated). A result
# whose summary says "interrupted" is shown as such, not ok. --video: ex08-ex11 also
# write video.mp4 (off by default: about 1 s of wall time per simulated second,
# bench/README.md). Usage errors exit 2. Details: scripts/regenerate.py.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case "${1:-}" in
  -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
esac
# The scheduler needs only Python's standard library (the figures find their own
# interpreter with matplotlib through python_with_matplotlib.sh).
for python in /usr/bin/python3 python3; do
  if command -v "$python" > /dev/null 2>&1; then
    exec "$python" "$root/scripts/regenerate.py" "$@"
  fi
done
echo "regenerate.sh: python3 not found (install it: scripts/install-deps.sh)" >&2
exit 1
