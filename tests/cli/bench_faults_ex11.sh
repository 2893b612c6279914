#!/usr/bin/env bash
# Bench fault suite (ctest label bench-faults), ex11 at the simulated robot (dofbox-sim
# --robot): SIGKILL at the number prompt after the first push (joints held), SIGINT and
# end of input at the next mass's Enter prompt, one trial's row in data.csv
# (tests/cli/bench_faults.py says what else is checked).
set -euo pipefail
source "$(dirname "$0")/bench_faults_robot.bash" "$1" "$2"
# Prompts: 1 first mass placed (Enter), 2 distance pushed [cm], 3 the next mass (Enter).
"$py" "$SRC/tests/cli/bench_faults.py" "$tmp/ctl" "$tmp/out" ex11_max_mass kill@2,kill@3,int@3,eof@3 -- \
  "$BIN/ex11_max_mass" "${robot_args[@]}" || fail "ex11 bench faults"
stop_sim
echo "ex11 bench faults: ok"
