#!/usr/bin/env bash
# dofbox identify end to end: against dofbox-sim in each dialect (the three built in
# and the docs' example file) it names that dialect and only that one, and shows the
# bytes; against a pseudo-terminal peer that answers garbage, and one that answers
# nothing, no dialect answers, the exit status is 1 and the advice says what to try
# next; an exercise that gets no answer points to identify.
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
example="$SRC/docs/example-dialect.toml"

for d in checked usb-iss usb-i2c "$example"; do
  start_sim --dialect "$d" --no-pace
  given=(); [ "$d" = "$example" ] && given=(--dialect "$d")  # a file not in data/dialects/: named
  rc=0; out=$(dofbox "${given[@]}" identify 2>&1) || rc=$?
  [ "$rc" -eq 0 ] || fail "identify against dofbox-sim --dialect $d exited $rc: $out"
  expect_contains "$out" "$d: answered:" "identify names $d"
  expect_contains "$out" "6 DOF BOX modules found" "identify scans in $d"
  expect_contains "$out" "result: the box on $tmp/bench speaks $d:" "identify's result for $d"
  expect_contains "$out" "nothing is written to a module" "identify says it writes nothing"
  [ "$(grep -c ': answered:' <<<"$out")" -eq 1 ] || fail "more than one dialect answered dofbox-sim --dialect $d: $out"
  # A program of the dialect works after it.
  out=$(dofbox --dialect "$d" scan) || fail "scan in $d after identify: $out"
  stop_sim
done

# A peer on a pseudo-terminal: "garbage" answers every write with the same bytes,
# "silent" reads and answers nothing.
peer() {  # MODE LINK
  /usr/bin/python3 - "$1" "$2" <<'PY' &
import os, pty, sys, time, tty, select
mode, link = sys.argv[1], sys.argv[2]
master, slave = pty.openpty()
tty.setraw(slave)
if os.path.lexists(link): os.remove(link)
os.symlink(os.ttyname(slave), link)
os.close(slave)  # the port is the client's alone (it opens it exclusively)
end = time.time() + 60
while time.time() < end:
    r, _, _ = select.select([master], [], [], 0.1)
    if not r: continue
    try:
        os.read(master, 256)
    except OSError:  # no client has the port open
        time.sleep(0.02)
        continue
    if mode == "garbage": os.write(master, b"??\xa5ERR\r\n")
PY
  peer_pid=$!
  for _ in $(seq 100); do [ -L "$2" ] && return 0; sleep 0.05; done
  fail "the $1 peer did not start"
}

peer garbage "$tmp/garbage"
rc=0; out=$("$BIN/dofbox" --port "$tmp/garbage" identify 2>&1) || rc=$?
[ "$rc" -eq 1 ] || fail "identify against garbage exited $rc: $out"
expect_contains "$out" "usb-iss: not this dialect: not a USB-ISS" "garbage: usb-iss refused"
expect_contains "$out" "received 3F 3F A5 45 52 52 0D 0A" "garbage: the bytes shown"
expect_contains "$out" "result: no known dialect answered" "garbage: no dialect"
expect_contains "$out" "something answers, but in no dialect the toolkit knows" "garbage: the advice"
kill "$peer_pid"; wait "$peer_pid" 2>/dev/null || true

peer silent "$tmp/silent"
rc=0; out=$("$BIN/dofbox" --port "$tmp/silent" identify 2>&1) || rc=$?
[ "$rc" -eq 1 ] || fail "identify against silence exited $rc: $out"
expect_contains "$out" "checked: no answer:" "silent: checked"
expect_contains "$out" "nothing answered at all: is the box powered" "silent: the advice"
# An exercise that gets no answer says what to run; its error is one line.
rc=0; "$BIN/ex02_backlash" --port "$tmp/silent" --yes --quick --out "$tmp/ex02" > "$tmp/ex02.out" 2> "$tmp/ex02.err" || rc=$?
[ "$rc" -eq 1 ] || fail "ex02 against silence exited $rc"
err=$(cat "$tmp/ex02.err")
expect_contains "$err" "dofbox --port $tmp/silent identify" "ex02 points to identify"
[ "$(wc -l < "$tmp/ex02.err")" -eq 1 ] || fail "ex02's error is not one line: $err"
kill "$peer_pid"; wait "$peer_pid" 2>/dev/null || true
# identify needs a port.
rc=0; out=$("$BIN/dofbox" identify 2>&1) || rc=$?
[ "$rc" -eq 2 ] || fail "identify without --port exited $rc: $out"
echo "identify: each simulated dialect found alone; garbage and silence found in none, with advice"
