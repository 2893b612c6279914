#!/usr/bin/env bash
# ex09 against dofbox-sim --robot: the gait control program drives the simulated
# MuJoCo robot through the translator's pseudo-terminal, exactly as it would drive the
# real robot through /dev/ttyUSB0; the robot's true position (control channel) must
# move forwards, then back.
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
start_sim --robot "$SRC/data/robots/inchworm.toml" --speed 2 --no-pace
x_of() { ctl robot | awk '{print $4}'; }
x0=$(x_of)
out=$(ctl modules); expect_contains "$out" "ok modules 0x10" "robot modules"
# --timeout-ms 2000: dofbox-sim --robot computes the robot's physics before it answers, which
# on a loaded 2-core machine (ctest -j2) takes longer than the 50 ms a real translator
# needs; this test is about the bench path, not its timing (timeouts: cli.dofbox_sim_faults).
"$BIN/ex09_gait_control" --port "$tmp/bench" --timeout-ms 2000 --run forward:4 --yes --no-video --out "$tmp/out" > "$tmp/fwd.log" 2>&1 \
  || { cat "$tmp/fwd.log"; fail "ex09 forwards through dofbox-sim"; }
x1=$(x_of)
"$BIN/ex09_gait_control" --port "$tmp/bench" --timeout-ms 2000 --run backward:4 --yes --no-video --out "$tmp/out" > "$tmp/bwd.log" 2>&1 \
  || { cat "$tmp/bwd.log"; fail "ex09 backwards through dofbox-sim"; }
x2=$(x_of)
echo "centre of mass x: start $x0 m, after forward:4 $x1 m, after backward:4 $x2 m"
awk -v a="$x0" -v b="$x1" -v c="$x2" 'BEGIN { exit !((b - a) > 0.03 && (c - b) < -0.03) }' \
  || fail "the robot did not walk forwards then backwards (x: $x0 -> $x1 -> $x2)"
[ -L "$tmp/out/ex09_gait_control/latest" ] || fail "ex09 through a port must write a bench run (latest)"
stop_sim
echo "ex09 through dofbox-sim --robot: ok"
