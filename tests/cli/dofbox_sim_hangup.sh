#!/usr/bin/env bash
# dofbox-sim killed (SIGKILL) in the middle of `dofbox monitor --count 1000`: the
# client stops within a bound, exits non-zero, and says which port hung up.
source "$(dirname "$0")/sim_helpers.bash" "$@"

start_sim
"$BIN/dofbox" --port "$tmp/bench" monitor --count 1000 --rate 20 >"$tmp/monitor.out" 2>"$tmp/monitor.err" &
mon_pid=$!
for _ in $(seq 100); do  # wait for the first tables
  [ "$(grep -c '^module' "$tmp/monitor.out" 2>/dev/null)" -ge 3 ] && break
  sleep 0.05
done
[ "$(grep -c '^module' "$tmp/monitor.out")" -ge 3 ] || fail "monitor printed no tables: $(cat "$tmp/monitor.err")"
kill -KILL "$sim_pid"
wait "$sim_pid" 2>/dev/null
sim_pid=""
killed_at=$(date +%s.%N)
rc=""
for _ in $(seq 100); do  # bound: 5 s
  if ! kill -0 "$mon_pid" 2>/dev/null; then
    rc=0; wait "$mon_pid" || rc=$?
    break
  fi
  sleep 0.05
done
if [ -z "$rc" ]; then kill -KILL "$mon_pid"; fail "dofbox monitor still running 5 s after dofbox-sim was killed"; fi
took=$(awk -v a="$killed_at" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
[ "$rc" -ne 0 ] || fail "dofbox monitor exited 0 after the line hung up"
err=$(cat "$tmp/monitor.err")
expect_contains "$err" "$tmp/bench" "error names the port"
expect_contains "$err" "hung up" "error says the line hung up"
echo "dofbox monitor stopped ${took} s after dofbox-sim was killed, exit $rc: $(head -1 "$tmp/monitor.err")"
