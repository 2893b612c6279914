#!/usr/bin/env bash
# Options as a new user types them: a mistyped option or subcommand gets the nearest
# name ("did you mean --out?") in one line and exit 2; shipped names stand for files
# (--robot dog, --gait dog_walk, --dialect usb-i2c's file by name); --help lists an
# option only where it changes something (ex05 asks nothing and has no --yes; ex07
# makes no video), and still accepts it from scripts; ex09's plan is --plan (--run its
# old name).
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
usage() {  # WANTED PROGRAM ARGS...: exit 2, one line on stderr containing WANTED
  local wanted="$1"; shift
  local rc=0
  "$BIN/$@" > "$tmp/out" 2> "$tmp/err" || rc=$?
  [ "$rc" -eq 2 ] || fail "$*: exit $rc, expected 2"
  [ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "$*: not one line: $(cat "$tmp/err")"
  expect_contains "$(cat "$tmp/err")" "$wanted" "$*"
}
usage "unknown option --ot (did you mean --out?)" ex05_pd_design --ot x
usage "unknown option --prot (did you mean --port?)" dofbox --prot /dev/ttyUSB0 scan
usage "unknown argument scna (did you mean scan?)" dofbox scna
usage "'dogg' is neither a file nor a name in" ex07_robot_design --robot dogg
usage "unknown translator dialect 'nope'" ex02_backlash --dialect nope
# Shipped names.
"$BIN/ex07_robot_design" --robot dog --quick --yes --out "$tmp/ex07" > "$tmp/ex07.log" || fail "ex07 --robot dog: $(tail -3 "$tmp/ex07.log")"
expect_contains "$(cat "$tmp/ex07.log")" "result: ok" "ex07 --robot dog"
out=$("$BIN/dofbox" --dialect usb-i2c scan) || fail "dofbox --dialect usb-i2c: $out"
out=$("$BIN/dofbox" --dialect "$SRC/data/dialects/checked.toml" scan) || fail "dofbox --dialect checked.toml: $out"
expect_contains "$out" "6 modules" "the checked dialect's file on the simulated bench"
# Listed where they do something, accepted everywhere.
help5=$("$BIN/ex05_pd_design" --help)
case "$help5" in *"--yes"*|*"--quick"*) fail "ex05 --help lists --yes or --quick: $help5" ;; esac
expect_contains "$help5" "--sweep-amplitude-counts" "ex05's sweep option"
help7=$("$BIN/ex07_robot_design" --help)
case "$help7" in *"--no-video"*) fail "ex07 --help lists --no-video" ;; esac
expect_contains "$help7" "a NAME in $SRC/data/robots/ (dog, inchworm) or a FILE" "ex07 --help states the search path"
"$BIN/ex05_pd_design" --yes --quick --efficiency 0.7 --out "$tmp/ex05" > /dev/null || fail "ex05 refuses --yes --quick from a script"
help9=$("$BIN/ex09_gait_control" --help)
expect_contains "$help9" "--plan" "ex09's --plan"
echo "typos get the nearest name; shipped names accepted; help lists what each program uses"
