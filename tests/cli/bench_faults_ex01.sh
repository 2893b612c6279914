#!/usr/bin/env bash
# Bench fault suite (ctest label bench-faults), ex01 at the simulated bench (dofbox-sim):
# SIGKILL, SIGINT and end of input at its prompts (tests/cli/bench_faults.py says what
# is checked: data kept, status and reason right, every motor off - after SIGKILL by the
# module watchdog within its time plus one cycle).
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
start_sim --speed 2 --no-pace --seed 4
py="$("$SRC/scripts/python_with_matplotlib.sh")"
# Prompt 1: before any measurement; 2: after the static friction; 3: after the first load sweep.
"$py" "$SRC/tests/cli/bench_faults.py" "$tmp/ctl" "$tmp/out" ex01_reducer_efficiency kill@1,kill@3,int@3,eof@2 -- \
  "$BIN/ex01_reducer_efficiency" --port "$tmp/bench" --quick || fail "ex01 bench faults"
stop_sim
echo "ex01 bench faults: ok"
