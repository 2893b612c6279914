#!/usr/bin/env bash
# dofbox-sim with --link and --control: the bench tool finds six modules through the
# link, register writes persist between runs, fixture actions change what the bus
# reads, SIGTERM exits cleanly and removes the link.
source "$(dirname "$0")/sim_helpers.bash" "$@"

start_sim --seed 3
first=$(head -1 "$tmp/sim.out")
expect_contains "$first" "dofbox-sim: serving 6 modules on /dev/pts/" "first line names the device"
dev=${first##* }
[ "$(readlink "$tmp/bench")" = "$dev" ] || fail "link $tmp/bench does not point at $dev"

out=$(dofbox scan) || fail "scan through the link"
[ "$(grep -c 'DOF BOX II module' <<<"$out")" -eq 6 ] || fail "scan: expected six modules: $out"
out=$("$BIN/dofbox" --port "$dev" scan) || fail "scan through $dev"
[ "$(grep -c 'DOF BOX II module' <<<"$out")" -eq 6 ] || fail "scan via /dev/pts: $out"

# Writes persist across dofbox runs (one simulated bench, many clients).
dofbox set position_setpoint 45deg -a 0x13 >/dev/null || fail "set 45deg"
out=$(dofbox get position_setpoint -a 0x13) || fail "get"
expect_contains "$out" "= 45 deg" "set then get through dofbox-sim"
dofbox gains --kp 40 --kp-div 3 --kd 200 --kd-div 2 -a 0x14 >/dev/null || fail "gains"
out=$(dofbox dump -a 0x14) || fail "dump"
expect_contains "$out" "KP                 raw 40" "dump after gains"
expect_contains "$out" "KD                 raw 200" "dump after gains"

# Control channel: ground truth and fixture actions.
out=$(ctl time); expect_contains "$out" "ok time " "time"
out=$(ctl angle 0x11); expect_contains "$out" "ok angle 0x11 " "angle"
expect_contains "$out" " deg" "angle in degrees"
out=$(ctl angle 0x60); expect_contains "$out" "error: " "angle of a missing module"
out=$(ctl frobnicate); expect_contains "$out" "error: unknown command" "unknown command"
out=$(ctl inertia 0x11 0.00552); expect_contains "$out" "ok inertia 0x11" "inertia"
out=$(ctl bar 0x12 0.2); expect_contains "$out" "ok bar 0x12 0.2 N m" "bar"
out=$(ctl bar 0x12 off); expect_contains "$out" "ok bar 0x12 off" "bar off"
out=$(ctl obstacle 0x12 -10); expect_contains "$out" "ok obstacle 0x12 -10 deg (below" "obstacle"
out=$(ctl obstacle 0x12 off); expect_contains "$out" "ok obstacle 0x12 off" "obstacle off"

# push moves the output of a module whose motor is off; the encoder sees it.
before=$(dofbox get encoder_position -a 0x10 | sed 's/.*raw \([-0-9]*\) .*/\1/')
out=$(ctl push 0x10 3); expect_contains "$out" "ok push 0x10 3 N" "push"
sleep 0.4
ctl push 0x10 0 >/dev/null
after=$(dofbox get encoder_position -a 0x10 | sed 's/.*raw \([-0-9]*\) .*/\1/')
[ "$((after - before))" -gt 20 ] || fail "push 0x10 3 N did not move the encoder: $before -> $after counts"
truth=$(ctl angle 0x10 | awk '{print $4}')
awk -v t="$truth" 'BEGIN { exit !(t > 0.04) }' || fail "push: true angle $truth rad"

# An obstacle stops a motor driven towards it.
dofbox set position_setpoint 0 -a 0x15 >/dev/null
out=$(ctl obstacle 0x15 10); expect_contains "$out" "(above" "obstacle above"
dofbox set pwm_setpoint 50 -a 0x15 >/dev/null || fail "pwm setpoint"
dofbox set mode 1 -a 0x15 --watchdog-ms 0 >/dev/null || fail "mode 1"
sleep 0.5
dofbox set mode 0 -a 0x15 >/dev/null
angle=$(ctl angle 0x15 | awk '{print $6}')
awk -v a="$angle" 'BEGIN { exit !(a > 5 && a <= 10.01) }' || fail "obstacle at 10 deg: output at $angle deg"

# reset: the module's registers go back to their reset values.
dofbox set pwm_limit 99 --raw -a 0x11 >/dev/null || fail "set pwm_limit"
out=$(ctl reset 0x11); expect_contains "$out" "ok reset 0x11" "reset"
out=$(dofbox get pwm_limit -a 0x11); expect_contains "$out" "raw 128" "pwm_limit after reset"
out=$(dofbox get status -a 0x11); expect_contains "$out" "raw 16" "reset flag after reset"

out=$(dofbox stop) || fail "stop"
expect_contains "$out" "motors off on 6 modules" "stop"
for a in 0x10 0x11 0x12 0x13 0x14 0x15; do
  expect_contains "$(dofbox get mode -a $a)" "raw 0 " "mode of $a after stop"
done

stop_sim
[ ! -e "$tmp/ctl" ] || fail "control socket left behind"
echo "dofbox-sim with --link and --control: ok"
