#!/usr/bin/env bash
# Bench fault suite (ctest label bench-faults), ex10 at the simulated robot (dofbox-sim
# --robot): SIGKILL at the first Enter prompt (joints held in position mode), at a
# number prompt and at an Enter prompt after a typed distance; SIGINT and end of input
# at a number prompt: the typed distance is a row of data.csv and a result of
# summary.json (tests/cli/bench_faults.py says what else is checked).
set -euo pipefail
source "$(dirname "$0")/bench_faults_robot.bash" "$1" "$2"
# Prompts: 1 start (Enter), 2 repetition 1 ready (Enter), 3 its distance [cm] (7.5 typed),
# 4 repetition 2 ready (Enter), 5 its distance [cm].
"$py" "$SRC/tests/cli/bench_faults.py" "$tmp/ctl" "$tmp/out" ex10_robot_speed kill@1,kill@3,kill@4,int@5,eof@5 -- \
  "$BIN/ex10_robot_speed" "${robot_args[@]}" || fail "ex10 bench faults"
stop_sim
echo "ex10 bench faults: ok"
