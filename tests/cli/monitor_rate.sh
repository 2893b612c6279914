#!/usr/bin/env bash
# dofbox monitor shows the refresh rate it achieves beside the one asked for, and warns
# once, with the wire time per refresh, when the bus cannot deliver 90 % of it: six
# modules (24 register reads a refresh) through dofbox-sim's paced 115200 baud line
# cannot be refreshed 200 times a second; 20 times they can, without a warning.
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
start_sim
dofbox monitor --rate 200 --count 120 > "$tmp/fast.out" 2> "$tmp/fast.err" || fail "monitor --rate 200"
last=$(grep "Hz requested" "$tmp/fast.out" | tail -1)
expect_contains "$last" "200 Hz requested" "monitor header"
achieved=$(echo "$last" | sed -n 's/.*requested, \([0-9.]*\) Hz achieved.*/\1/p')
[ -n "$achieved" ] || fail "no achieved rate in: $last"
awk -v a="$achieved" 'BEGIN { exit !(a > 5 && a < 180) }' || fail "achieved $achieved Hz of 200 on a 115200 baud line"
[ "$(grep -c "warning" "$tmp/fast.err")" -eq 1 ] || fail "expected one warning, got: $(cat "$tmp/fast.err")"
expect_contains "$(cat "$tmp/fast.err")" "reads 24 registers of 6 module(s)" "the warning's reason"
expect_contains "$(cat "$tmp/fast.err")" "ms on the bus per refresh" "the warning's wire time"
dofbox monitor --rate 20 --count 30 > "$tmp/slow.out" 2> "$tmp/slow.err" || fail "monitor --rate 20"
slow=$(grep "Hz requested" "$tmp/slow.out" | tail -1 | sed -n 's/.*requested, \([0-9.]*\) Hz achieved.*/\1/p')
awk -v a="$slow" 'BEGIN { exit !(a > 18 && a < 22) }' || fail "achieved $slow Hz of 20"
[ ! -s "$tmp/slow.err" ] || fail "a warning at 20 Hz: $(cat "$tmp/slow.err")"
echo "monitor: 200 Hz asked, $achieved achieved (warned: $(cat "$tmp/fast.err")); 20 Hz asked, $slow achieved"
stop_sim
