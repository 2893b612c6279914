#!/usr/bin/env bash
# Bench fault suite (ctest label bench-faults), ex02 at the simulated bench (dofbox-sim):
# SIGKILL, SIGINT and end of input at its prompts, an Enter prompt (push the rod end)
# and a number prompt (the ruler) (tests/cli/bench_faults.py says what is checked).
# Prompts: 1 bar, 2 ruler in place, 3 push +, 4 its reading [mm], 5 push -, 6 its reading,
# 7 let go (then the first position's row is written), 8 push + at the second position.
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
start_sim --speed 2 --no-pace --seed 4
py="$("$SRC/scripts/python_with_matplotlib.sh")"
"$py" "$SRC/tests/cli/bench_faults.py" "$tmp/ctl" "$tmp/out" ex02_backlash kill@1,kill@4,int@5,eof@8 -- \
  "$BIN/ex02_backlash" --port "$tmp/bench" --quick || fail "ex02 bench faults"
stop_sim
echo "ex02 bench faults: ok"
