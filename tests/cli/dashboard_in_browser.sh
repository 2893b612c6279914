#!/usr/bin/env bash
# `dofbox dashboard` on the simulated bench, opened in headless Chromium
# (tests/dashboard/browser_dashboard.py): the page opens, the plots update, ex05's gains
# and a step go through the page's own controls and the captured rise time is read back
# and compared with the model's; bad input is refused in words and leaves the module as
# it was; a second page only watches; closing the page stops every motor. Then: the
# dashboard listens on loopback unless told otherwise (with a warning), shows who holds
# a port that is taken, and stops every motor on SIGTERM.
# DOFBOX_DASHBOARD_SCREENSHOT=PATH keeps the page's screenshot (docs/images/dashboard.png).
source "$(dirname "$0")/sim_helpers.bash" "$@"
python=/usr/bin/python3
[ -x "$python" ] || python="$(command -v python3)"

wait_for_url() {  # OUTFILE PID: prints the URL the dashboard printed
  for _ in $(seq 200); do
    url=$(grep -o 'http://[^ ]*' "$1" 2>/dev/null | head -1 || true)
    if [ -n "$url" ]; then echo "$url"; return 0; fi
    kill -0 "$2" 2>/dev/null || { cat "$1" "$1.err" >&2 2>/dev/null; fail "dofbox dashboard exited at start"; }
    sleep 0.05
  done
  fail "dofbox dashboard printed no URL within 10 s"
}

# ex05's design: the gains the page programs and the model the step is drawn against.
"$BIN/ex05_pd_design" --quick --yes --out "$tmp/results" > "$tmp/ex05.out" 2>&1 || { cat "$tmp/ex05.out" >&2; fail "ex05"; }
summary="$tmp/results/ex05_pd_design/summary.json"
[ -f "$summary" ] || fail "ex05 wrote no $summary"

"$BIN/dofbox" dashboard --http-port 0 --out "$tmp/results" > "$tmp/dash.out" 2> "$tmp/dash.out.err" &
dash=$!
url=$(wait_for_url "$tmp/dash.out" "$dash")
case "$url" in http://127.0.0.1:*) ;; *) fail "the dashboard does not listen on loopback by default: $url" ;; esac
if grep -q WARNING "$tmp/dash.out.err"; then fail "a warning on loopback: $(cat "$tmp/dash.out.err")"; fi
shot="$tmp/dashboard.png"
"$python" "$SRC/tests/dashboard/browser_dashboard.py" "$url" --ex05 "$summary" --screenshot "$shot" ||
  { echo "--- dashboard stdout/stderr:" >&2; cat "$tmp/dash.out" "$tmp/dash.out.err" >&2; fail "the page's check"; }
grep -q "model for the step prediction: ex05_pd_design's plant" "$tmp/dash.out" || fail "model: $(cat "$tmp/dash.out")"
grep -q "the page that held the controls closed" "$tmp/dash.out.err" || fail "no motors-off on closing: $(cat "$tmp/dash.out.err")"
[ "$(head -c 8 "$shot" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] || fail "the screenshot is not a PNG"
if [ -n "${DOFBOX_DASHBOARD_SCREENSHOT:-}" ]; then cp "$shot" "$DOFBOX_DASHBOARD_SCREENSHOT"; fi
kill -TERM "$dash"
rc=0; wait "$dash" || rc=$?
[ "$rc" -eq 130 ] || fail "dashboard after SIGTERM: exit $rc, expected 130"
grep -q "interrupted: every motor off" "$tmp/dash.out.err" || fail "SIGTERM: $(cat "$tmp/dash.out.err")"

# Listening elsewhere is said out loud.
"$BIN/dofbox" dashboard --http-port 0 --listen 0.0.0.0 > "$tmp/any.out" 2> "$tmp/any.out.err" &
any=$!
wait_for_url "$tmp/any.out" "$any" > /dev/null
sleep 0.2
grep -q "WARNING: the dashboard listens on 0.0.0.0" "$tmp/any.out.err" || fail "no warning for 0.0.0.0: $(cat "$tmp/any.out.err")"
kill -TERM "$any"; wait "$any" 2>/dev/null || true
for args in "--listen nowhere|--listen nowhere: not an IP address" "--rate 0|--rate: 0 is outside 1 .. 500 Hz" \
            "--http-port 70000|--http-port: 70000 is outside 0 .. 65535"; do
  rc=0; out=$("$BIN/dofbox" --watchdog-ms 500 dashboard ${args%%|*} 2>&1) || rc=$?
  [ "$rc" -eq 2 ] || fail "dashboard ${args%%|*}: exit $rc, expected 2: $out"
  expect_contains "$out" "${args#*|}" "dashboard ${args%%|*}"
  [ "$(wc -l <<<"$out")" -eq 1 ] || fail "dashboard ${args%%|*}: not one line: $out"
done
rc=0; out=$("$BIN/dofbox" --watchdog-ms 0 dashboard 2>&1) || rc=$?
[ "$rc" -eq 2 ] || fail "dashboard --watchdog-ms 0: exit $rc, expected 2: $out"
expect_contains "$out" "the dashboard drives motors only with the watchdog armed" "--watchdog-ms 0"

# A port another program holds: the page names the holder, and the bench opens once it is gone.
start_sim --seed 3
dev=$(readlink "$tmp/bench")
sh -c "exec 3<>$dev; exec sleep 60" &
holder=$!
for _ in $(seq 100); do
  ls -l /proc/$holder/fd 2>/dev/null | grep -q "$dev" && [ "$(cat /proc/$holder/comm 2>/dev/null)" = sleep ] && break
  sleep 0.05
done
"$BIN/dofbox" --port "$tmp/bench" dashboard --http-port 0 > "$tmp/busy.out" 2> "$tmp/busy.out.err" &
busy=$!
url=$(wait_for_url "$tmp/busy.out" "$busy")
"$python" "$SRC/tests/dashboard/browser_dashboard.py" "$url" --busy-holder "$holder" ||
  { cat "$tmp/busy.out" "$tmp/busy.out.err" >&2; fail "the port-taken check"; }
wait "$holder" 2>/dev/null || true
grep -q "port busy: PID $holder (sleep)" "$tmp/busy.out.err" || fail "busy: $(cat "$tmp/busy.out.err")"
kill -TERM "$busy"; wait "$busy" 2>/dev/null || true
stop_sim
echo "dashboard in browser: ok"
