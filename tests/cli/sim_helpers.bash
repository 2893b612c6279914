# Shared by the CLI tests (sourced, not a test itself: the tests are *.sh).
#   source sim_helpers.bash BIN_DIR SOURCE_DIR
# Gives: $BIN, $SRC, $tmp (removed at exit), fail MSG, start_sim ARGS..., stop_sim,
# ctl COMMAND (one fixture command over the control socket; prints the reply),
# expect_contains TEXT WANTED WHAT.
set -u
BIN="$1"
SRC="$2"
tmp="$(mktemp -d)"
sim_pid=""
cleanup() {
  if [ -n "$sim_pid" ]; then kill -KILL "$sim_pid" 2>/dev/null; wait "$sim_pid" 2>/dev/null; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

fail() {
  echo "FAIL: $*" >&2
  if [ -f "$tmp/sim.err" ]; then echo "--- dofbox-sim stderr:" >&2; cat "$tmp/sim.err" >&2; fi
  exit 1
}

expect_contains() {  # TEXT WANTED WHAT
  case "$1" in
    *"$2"*) ;;
    *) fail "$3: expected '$2' in: $1" ;;
  esac
}

# Starts dofbox-sim with a link at $tmp/bench and a control socket at $tmp/ctl.
start_sim() {
  rm -f "$tmp/bench"
  "$BIN/dofbox-sim" --link "$tmp/bench" --control "$tmp/ctl" --no-stdin "$@" >"$tmp/sim.out" 2>"$tmp/sim.err" &
  sim_pid=$!
  for _ in $(seq 200); do
    if [ -L "$tmp/bench" ] && [ -S "$tmp/ctl" ]; then return 0; fi
    kill -0 "$sim_pid" 2>/dev/null || fail "dofbox-sim $* exited at start"
    sleep 0.05
  done
  fail "dofbox-sim $* did not create $tmp/bench within 10 s"
}

# SIGTERM; expects a clean exit (status 0) and the link removed.
stop_sim() {
  kill -TERM "$sim_pid"
  local rc=0
  wait "$sim_pid" || rc=$?
  sim_pid=""
  [ "$rc" -eq 0 ] || fail "dofbox-sim exited with $rc after SIGTERM"
  [ ! -e "$tmp/bench" ] && [ ! -L "$tmp/bench" ] || fail "dofbox-sim left its link $tmp/bench behind"
}

ctl() {
  printf '%s\n' "$*" | socat -t 2 - "UNIX-CONNECT:$tmp/ctl"
}

dofbox() {
  "$BIN/dofbox" --port "$tmp/bench" "$@"
}
