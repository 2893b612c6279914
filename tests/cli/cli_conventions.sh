#!/usr/bin/env bash
# Command-line conventions (issue 12): every bad option is refused at parse time with
# exit 2 and ONE line on stderr naming the option and its valid range, in the unit the
# user typed; nothing runs, nothing is written (no result folder, not even in the
# default results root), nothing is programmed into a module. --version on every
# program. Fast: no exercise runs.
source "$(dirname "$0")/sim_helpers.bash" "$@"

export DOFBOX_RESULTS_DIR="$tmp/default_results"  # where an empty --out would write
out="$tmp/out"

# refuse PROGRAM EXPECTED_TEXT ARGS...: exit 2, exactly one stderr line holding the
# text, nothing on stdout (the title is printed only once the exercise opens), no
# result folder.
refuse() {
  local program="$1" wanted="$2"
  shift 2
  local rc=0
  "$BIN/$program" "$@" >"$tmp/stdout" 2>"$tmp/stderr" </dev/null || rc=$?
  local err
  err="$(cat "$tmp/stderr")"
  [ "$rc" -eq 2 ] || fail "$program $*: exit $rc, expected 2 (stderr: $err)"
  [ "$(wc -l <"$tmp/stderr")" -eq 1 ] || fail "$program $*: expected one stderr line, got: $err"
  expect_contains "$err" "$program: error: " "$program $*"
  expect_contains "$err" "$wanted" "$program $*"
  [ ! -s "$tmp/stdout" ] || fail "$program $*: it started (stdout: $(head -3 "$tmp/stdout"))"
  [ ! -e "$out" ] || fail "$program $*: wrote $out"
  [ ! -e "$DOFBOX_RESULTS_DIR" ] || fail "$program $*: wrote the default results root"
}

# Ranges in the unit typed: 45 deg is fine (it used to be refused as 0.785 rad) ...
"$BIN/ex01_reducer_efficiency" --range-deg 45 --help >/dev/null || fail "--range-deg 45 refused"
# ... and 600 deg is not (it used to be accepted).
refuse ex01_reducer_efficiency "--range-deg: 600 is outside 10 .. 85 deg" --range-deg 600 --out "$out"
refuse ex01_reducer_efficiency "--range-deg: 5 is outside 10 .. 85 deg" --range-deg 5 --out "$out"
refuse ex01_reducer_efficiency "--speed: 2 is outside 0.01 .. 1 rad/s" --speed 2 --out "$out"
refuse ex01_reducer_efficiency "--loads: -0.1 is outside 0 .. 1 N m" --loads 0.1 -0.1 --out "$out"

# Common options of every exercise: no wrapped seed, no empty --out / --port, an
# address in range, unknown options and missing values.
for ex in ex01_reducer_efficiency ex02_backlash ex03_resolution ex04_transfer_function ex05_pd_design \
          ex06_step_response ex07_robot_design ex08_joint_trajectory ex09_gait_control ex10_robot_speed \
          ex11_max_mass; do
  refuse "$ex" "--seed: '-5' is not a seed (an integer 0 .. 4294967295)" --seed -5 --out "$out"
  refuse "$ex" "--seed: '1.5' is not a seed" --seed 1.5 --out "$out"
  refuse "$ex" "--out: empty; give a folder or leave the option out" --out ""
  refuse "$ex" "--no-such-option" --no-such-option --out "$out"
  refuse "$ex" "--out: 1 required" --out
  v="$("$BIN/$ex" --version)" || fail "$ex --version"
  expect_contains "$v" "$ex (dofbox " "$ex --version"
done
for ex in ex01_reducer_efficiency ex02_backlash ex03_resolution ex04_transfer_function ex06_step_response; do
  refuse "$ex" "--address: address '0x05': not an I2C device address (0x08..0x77" --address 0x05 --out "$out"
  refuse "$ex" "--port: empty; give a serial port" --port "" --out "$out"
done

# ex06's gains within the register map (data/registers.toml): 70000 used to wrap to
# 4464 and be programmed, -5 used to be ignored. Refused before the bench is opened
# (refuse checks that nothing was printed: no "bench:" line).
refuse ex09_gait_control "--timeout-ms: 0 is outside 1 .. 10000 ms" --timeout-ms 0 --out "$out"
refuse ex01_reducer_efficiency "--timeout-ms: 20000 is outside 1 .. 10000 ms" --timeout-ms 20000 --out "$out"
refuse ex06_step_response "--KP: 70000 is outside 0 .. 32767" --KP 70000 --out "$out"
refuse ex06_step_response "--KP: -5 is outside 0 .. 32767" --KP -5 --out "$out"
refuse ex06_step_response "--KD: '1.5' is not an integer (0 .. 32767 (register KD))" --KD 1.5 --out "$out"
refuse ex06_step_response "--KpDivPos: 16 is outside 0 .. 15" --KpDivPos 16 --out "$out"
refuse ex06_step_response "--KdDivPos: -1 is outside 0 .. 15" --KdDivPos -1 --out "$out"
refuse ex06_step_response "--record-s: 1e9 is outside 0.1 .. 10 s" --record-s 1e9 --out "$out"
refuse ex06_step_response "--amplitudes-counts: 0 is outside 1 .. 1400 counts" --amplitudes-counts 3 0 --out "$out"
refuse ex06_step_response "--load-g-m2: -1 is outside 0 .. 50 g m^2" --load-g-m2 -1 --out "$out"
refuse ex06_step_response "--ex05-summary: $tmp/typo.json: no such file" --ex05-summary "$tmp/typo.json" --out "$out"

# ex05: a summary named explicitly that is missing is an error, not the nominal value.
refuse ex05_pd_design "--ex01-summary: /typo.json: no such file" --ex01-summary /typo.json --out "$out"
refuse ex05_pd_design "--bandwidth-hz: 200 is outside 0.1 .. 132 Hz" --bandwidth-hz 200 --out "$out"
refuse ex05_pd_design "--overshoot-pct: -3 is outside 0 .. 100 %" --overshoot-pct -3 --out "$out"
refuse ex05_pd_design "--efficiency: 1.5 is outside 0.01 .. 1" --efficiency 1.5 --out "$out"
refuse ex05_pd_design "--large-step-counts: 0 is outside 1 .. 1400 counts" --large-step-counts 0 --out "$out"
refuse ex04_transfer_function "--pwm: 200 is outside 1 .. 127" --pwm 30 200 --out "$out"
refuse ex04_transfer_function "--load-g-m2: 1e6 is outside 0 .. 50 g m^2" --load-g-m2 1e6 --out "$out"
refuse ex10_robot_speed "--distance: 0.3 is outside 0.5 .. 5 m" --distance 0.3 --out "$out"
refuse ex10_robot_speed "--repetitions: 5 is outside 10 .. 1000" --repetitions 5 --out "$out"
refuse ex11_max_mass "--payload-friction: 0 is outside 0.05 .. 2" --payload-friction 0 --out "$out"
refuse ex11_max_mass "--min-speed: -1 is outside 0.001 .. 0.05 m/s" --min-speed -1 --out "$out"
refuse ex09_gait_control "--plan:" --plan "sideways:2" --out "$out"

# dofbox: CLI11's own codes (104-114) never leak; every usage error is 2, one line.
refuse dofbox "--timeout-ms: -1 is outside 1 .. 10000 ms" --timeout-ms -1 scan
refuse dofbox "--seed: '-5' is not a seed" --seed -5 scan
refuse dofbox "--port: empty" --port "" scan
refuse dofbox "--retries: 99 is outside 0 .. 10" --retries 99 scan
refuse dofbox "--modules: 0 is outside 1 .. 16" --modules 0 scan
refuse dofbox "--watchdog-ms: 70000 is outside 0 .. 60000 ms" --watchdog-ms 70000 scan
refuse dofbox "--count: -1 is outside 0 .. 1000000000" monitor --count -1
refuse dofbox "--address: address '0x05'" --address 0x05 dump
refuse dofbox "A subcommand is required"
refuse dofbox "not expected: --bogus" scan --bogus
refuse dofbox "--kp is required" gains --kd 1 --kp-div 1 --kd-div 1
v="$("$BIN/dofbox" --version)" || fail "dofbox --version"
expect_contains "$v" "dofbox " "dofbox --version"

# dofbox-sim: the same (it would otherwise start serving).
refuse dofbox-sim "--drop-every: -3 is outside 0 .. 1000000000" --no-stdin --drop-every -3
refuse dofbox-sim "--modules: 17 is outside 1 .. 16" --no-stdin --modules 17
refuse dofbox-sim "--seed: '-1' is not a seed" --no-stdin --seed -1
refuse dofbox-sim "--fault-seed: '-1' is not a seed" --no-stdin --fault-seed -1
refuse dofbox-sim "--corrupt-rate: 2 is outside 0 .. 1" --no-stdin --corrupt-rate 2
refuse dofbox-sim "--speed: 0 is outside 0.01 .. 1000" --no-stdin --speed 0
refuse dofbox-sim "--nack-address: address '0x05'" --no-stdin --nack-address 0x05
refuse dofbox-sim "--robot: $tmp/typo.toml: no such file" --no-stdin --robot "$tmp/typo.toml"
refuse dofbox-sim "--link: empty" --no-stdin --link ""
refuse dofbox-sim "not expected: --bogus" --no-stdin --bogus
v="$("$BIN/dofbox-sim" --version)" || fail "dofbox-sim --version"
expect_contains "$v" "dofbox-sim " "dofbox-sim --version"

# Nothing programmed: against a running dofbox-sim, out-of-range gains are refused and
# the module keeps its KP.
start_sim --seed 3 --no-pace
before="$(dofbox get KP)" || fail "dofbox get KP"
refuse dofbox "--kp: 70000 is outside 0 .. 32767" --port "$tmp/bench" gains --kp 70000 --kp-div 1 --kd 1 --kd-div 1
refuse dofbox "--kp: -5 is outside 0 .. 32767" --port "$tmp/bench" gains --kp -5 --kp-div 1 --kd 1 --kd-div 1
after="$(dofbox get KP)" || fail "dofbox get KP"
[ "$before" = "$after" ] || fail "KP changed by a refused command: '$before' -> '$after'"
# A register write outside its limits is refused before anything is sent: exit 2 too.
rc=0; dofbox set KP 70000 --raw >/dev/null 2>"$tmp/stderr" || rc=$?
[ "$rc" -eq 2 ] || fail "dofbox set KP 70000 --raw: exit $rc, expected 2"
expect_contains "$(cat "$tmp/stderr")" "outside the register's limits" "set KP 70000"
[ "$(dofbox get KP)" = "$before" ] || fail "KP changed by a refused set"
stop_sim

# Scripts: usage errors exit 2 with one line.
for s in build.sh install-deps.sh; do
  rc=0; bash "$SRC/scripts/$s" --bogus >/dev/null 2>"$tmp/stderr" || rc=$?
  [ "$rc" -eq 2 ] && [ "$(wc -l <"$tmp/stderr")" -eq 1 ] || fail "scripts/$s --bogus: exit $rc: $(cat "$tmp/stderr")"
done
rc=0; bash "$SRC/scripts/fuzz.sh" -5 >/dev/null 2>"$tmp/stderr" || rc=$?
[ "$rc" -eq 2 ] || fail "scripts/fuzz.sh -5: exit $rc"
expect_contains "$(cat "$tmp/stderr")" "SECONDS '-5' is not a positive integer" "fuzz.sh -5"

echo "command-line conventions: every bad option exit 2 with one line, nothing written or programmed"
