#!/usr/bin/env bash
# No child the toolkit starts inherits the serial port, a pseudo-terminal or a socket:
# the ffmpeg of a robot exercise's video is started once at a bench (ex09 --port against
# dofbox-sim --robot: rendered from the encoder readings while the port is open) and
# once on the simulated robot (ex09 without --port: the simulated bench's pty open).
# An ffmpeg first on PATH writes the descriptors it holds (/proc/$$/fd) and runs the real
# one. (The plot scripts and the browser are started by scripts, not by a program that
# holds a port: the C++ toolkit starts no other child; tests/test_bench_connection.cpp
# spawns a plain child beside an open bench.)
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
real_ffmpeg=$(command -v ffmpeg) || { echo "no ffmpeg: nothing to check"; exit 0; }
mkdir -p "$tmp/fakebin"
cat > "$tmp/fakebin/ffmpeg" <<SH
#!/bin/sh
# ls runs in a child: the shell's own descriptors stay as ffmpeg got them (a redirected
# loop would make the shell save its stdout on a descriptor of its own).
ls -l /proc/\$\$/fd | awk '\$9 > 2 { print \$9, \$11 }' >> "$tmp/fds.log"
echo "--" >> "$tmp/fds.log"
exec "$real_ffmpeg" "\$@"
SH
chmod +x "$tmp/fakebin/ffmpeg"
gait="$tmp/short_wave.toml"
{
  printf '[gait]\nname = "short_wave"\nrobot = "inchworm"\nperiod_s = 0.4\ninterpolation = "linear"\n'
  printf '\n[[keyframe]]\nphase = 0.0\n[keyframe.angles_deg]\n'; for m in m1 m2 m3 m4 m5 m6; do echo "$m = 4.0"; done
  printf '\n[[keyframe]]\nphase = 0.5\n[keyframe.angles_deg]\n'; for m in m1 m2 m3 m4 m5 m6; do echo "$m = -4.0"; done
} > "$gait"
start_sim --robot "$SRC/data/robots/inchworm.toml"
PATH="$tmp/fakebin:$PATH" "$BIN/ex09_gait_control" --port "$tmp/bench" --timeout-ms 2000 --gait "$gait" \
  --run forward:2 --yes --out "$tmp/out" > "$tmp/bench.log" 2>&1 || { cat "$tmp/bench.log"; fail "ex09 --port"; }
PATH="$tmp/fakebin:$PATH" "$BIN/ex09_gait_control" --gait "$gait" --run forward:2 --yes --out "$tmp/out" \
  > "$tmp/sim.log" 2>&1 || { cat "$tmp/sim.log"; fail "ex09 simulated"; }
[ -f "$tmp/fds.log" ] || fail "ffmpeg was never started (bench.log: $(grep '^video' "$tmp/bench.log"))"
starts=$(grep -c '^--$' "$tmp/fds.log")
[ "$starts" -ge 2 ] || fail "ffmpeg started $starts times, expected 2: $(cat "$tmp/fds.log")"
if grep -E '/dev/pts/|ptmx|socket:|'"$tmp/bench" "$tmp/fds.log"; then
  fail "ffmpeg inherited the above descriptors of the toolkit"
fi
echo "ffmpeg started $starts times (bench and simulated), holding only: $(grep -v '^--$' "$tmp/fds.log" | sort -u | tr '\n' ';')"
stop_sim
echo "no descriptor leaks: ok"
