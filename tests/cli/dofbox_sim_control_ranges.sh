#!/usr/bin/env bash
# dofbox-sim's control channel refuses what no bench can do (each numeric argument has a
# physical range, docs/protocol.md), answers every line exactly once (an empty one too)
# and refuses embedded NUL bytes; a refused command changes nothing.
source "$(dirname "$0")/sim_helpers.bash" "$@"

start_sim --seed 3
send() {  # RAW_BYTES (printf format): exactly what the client writes
  printf "$1" | socat -t 2 - "UNIX-CONNECT:$tmp/ctl"
}
refuse() {  # COMMAND EXPECTED_TEXT
  local out
  out=$(ctl "$1")
  expect_contains "$out" "error: " "'$1' refused"
  expect_contains "$out" "$2" "'$1' names the range"
  [ "$(wc -l <<<"$out")" -eq 1 ] || fail "'$1': expected one reply line, got: $out"
}
refuse "push 0x10 1e308" "force at the rod end 1e308 N is outside -50 .. 50 N"
refuse "push 0x10 -51" "outside -50 .. 50 N"
refuse "obstacle 0x10 1e9" "obstacle angle 1e9 deg is outside -180 .. 180 deg"
refuse "obstacle 0x10 -181" "outside -180 .. 180 deg"
refuse "bar 0x10 2.5" "gravity torque amplitude m g l 2.5 N m is outside 0 .. 2 N m"
refuse "bar 0x10 -0.1" "outside 0 .. 2 N m"
refuse "inertia 0x10 1" "added inertia 1 kg m^2 is outside 0 .. 0.05 kg m^2"
refuse "push 0x10 nan" "is not finite"
refuse "push 0x10 0x1p3" "is hexadecimal"
refuse "push 0x10 1e-400" "underflow"
refuse "push 0x05 1" "not an I2C device address (0x08..0x77"
# The limits themselves are accepted.
expect_contains "$(ctl push 0x10 50)" "ok push 0x10 50 N" "push at the limit"
ctl push 0x10 0 >/dev/null
expect_contains "$(ctl obstacle 0x11 -180)" "ok obstacle 0x11 -180 deg" "obstacle at the limit"
ctl obstacle 0x11 off >/dev/null
after=$(ctl angle 0x10)
angle_rad=$(awk '{print $4}' <<<"$after")
awk -v a="$angle_rad" 'BEGIN { exit !(a > -3.2 && a < 3.2) }' || fail "output shaft thrown to $angle_rad rad"

# Every line gets exactly one reply.
out=$(send '\n')
[ "$out" = "error: empty command (try: help)" ] || fail "empty line: got '$out'"
out=$(send '   \n')
[ "$out" = "error: empty command (try: help)" ] || fail "blank line: got '$out'"
out=$(send 'time\nmodules\n\n')
[ "$(wc -l <<<"$out")" -eq 3 ] || fail "three lines, three replies expected: $out"
out=$(send 'time\0junk\n' | tr -d '\0')
expect_contains "$out" "error: NUL byte at position 4 of the command" "NUL refused"
[ "$(wc -l <<<"$out")" -eq 1 ] || fail "NUL line: one reply expected: $out"
stop_sim
echo "control channel: ranges refused, one reply per line, NUL refused"
