#!/usr/bin/env bash
# dofbox without --port: the built-in simulated bench. Scan, get/set/dump/gains/stop,
# range checks (nothing sent, non-zero exit, message naming the limit), the register
# table generator.
source "$(dirname "$0")/sim_helpers.bash" "$@"
D="$BIN/dofbox"

out=$("$D" scan) || fail "dofbox scan exited $?"
[ "$(grep -c 'DOF BOX II module' <<<"$out")" -eq 6 ] || fail "scan: expected six modules: $out"
expect_contains "$out" "0x10" "scan"
expect_contains "$out" "0x15" "scan"

out=$("$D" --modules 3 scan) || fail "dofbox --modules 3 scan"
[ "$(grep -c 'DOF BOX II module' <<<"$out")" -eq 3 ] || fail "scan with 3 simulated modules: $out"

out=$("$D" get device_id) || fail "get device_id"
expect_contains "$out" "raw 219 (0xDB)" "get device_id"
out=$("$D" get position_max -a 0x12) || fail "get position_max"
expect_contains "$out" "module 0x12 position_max: raw 768 = 1.5708 rad = 90 deg" "get position_max"

out=$("$D" set position_setpoint 30deg) || fail "set position_setpoint 30deg"
expect_contains "$out" "raw 256 = 0.523599 rad = 30 deg; read back raw 256" "set 30deg"
out=$("$D" set position_setpoint -0.5) || fail "set position_setpoint -0.5 (rad)"
expect_contains "$out" "read back raw -244" "set -0.5 rad"
out=$("$D" set pwm_limit 100 --raw) || fail "set --raw"
expect_contains "$out" "read back raw 100" "set pwm_limit --raw"
out=$("$D" set watchdog_timeout 250ms) || fail "set watchdog 250ms"
expect_contains "$out" "read back raw 250 = 0.25 s" "set watchdog_timeout 250ms"

# Out of range: non-zero exit, the limit named, nothing sent.
if err=$("$D" set position_setpoint 100deg 2>&1); then fail "set position_setpoint 100deg succeeded"; fi
expect_contains "$err" "[-90, 90] deg" "100deg refused"
expect_contains "$err" "nothing sent" "100deg refused"
if err=$("$D" set pwm_setpoint 200 2>&1); then fail "set pwm_setpoint 200 succeeded"; fi
expect_contains "$err" "[-128, 127]" "pwm 200 refused"
if err=$("$D" set mode 7 2>&1); then fail "set mode 7 succeeded"; fi
if err=$("$D" set encoder_position 3 2>&1); then fail "set of a read-only register succeeded"; fi
expect_contains "$err" "read-only" "read-only"
if err=$("$D" get no_such_register 2>&1); then fail "get of an unknown register succeeded"; fi
expect_contains "$err" "no_such_register" "unknown register"
if err=$("$D" set position_setpoint 30furlongs 2>&1); then fail "unknown unit accepted"; fi
expect_contains "$err" "unknown unit" "unknown unit"
if err=$("$D" gains --kp 40000 --kp-div 3 --kd 1 --kd-div 0 2>&1); then fail "gains KP 40000 accepted"; fi
expect_contains "$err" "KP" "gains out of range"

out=$("$D" set mode 3) || fail "set mode 3"
expect_contains "$out" "watchdog 500 ms" "a motor-enabling command arms the watchdog"
out=$("$D" set mode 3 --watchdog-ms 0) || fail "set mode 3 --watchdog-ms 0"
expect_contains "$out" "watchdog off" "--watchdog-ms 0"

out=$("$D" gains --kp 40 --kp-div 3 --kd 200 --kd-div 2) || fail "gains"
expect_contains "$out" "KP 40 KpDivPos 3 KD 200 KdDivPos 2" "gains read back"
expect_contains "$out" "Kp = 5 PWM/count" "gains continuous Kp"
expect_contains "$out" "Td = 0.0378788 s" "gains continuous Td"

out=$("$D" dump -a 0x11) || fail "dump"
[ "$(grep -c 'raw' <<<"$out")" -ge 20 ] || fail "dump: too few registers: $out"
expect_contains "$out" "device_id          raw 219" "dump"

out=$("$D" monitor --count 3) || fail "monitor --count 3"
[ "$(grep -c '^0x1' <<<"$out")" -eq 18 ] || fail "monitor: expected 3 tables of 6 modules: $out"

out=$("$D" stop) || fail "stop"
expect_contains "$out" "motors off on 6 modules" "stop"

"$D" registers --markdown >"$tmp/table.md" || fail "registers --markdown"
sed -n '/^| address/,$p' "$SRC/docs/registers.md" >"$tmp/doc.md"
diff "$tmp/table.md" "$tmp/doc.md" >/dev/null || fail "registers --markdown differs from docs/registers.md"

echo "dofbox on the built-in simulated bench: ok"
