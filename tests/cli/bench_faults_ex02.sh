#!/usr/bin/env bash
# Bench fault suite (ctest label bench-faults), ex02 at the simulated bench (dofbox-sim):
# SIGKILL, SIGINT and end of input at its prompts, an Enter prompt (push the rod end)
# and a number prompt (the ruler) (tests/cli/bench_faults.py says what is checked).
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
start_sim --speed 2 --no-pace --seed 4
py="$("$SRC/scripts/python_with_matplotlib.sh")"
"$py" "$SRC/tests/cli/bench_faults.py" "$tmp/ctl" "$tmp/out" ex02_backlash kill@1,kill@2,int@3,eof@3 -- \
  "$BIN/ex02_backlash" --port "$tmp/bench" --quick || fail "ex02 bench faults"
echo "ex02 bench faults: ok"
