#!/usr/bin/env bash
# Issue 11, "Must hold": the live window (GLFW) started under Xvfb, for real. Its
# screenshots (glReadPixels of the window) must not be blank, on the simulated robot,
# against dofbox-sim --robot through its pseudo-terminal (the real-bench road: encoder
# positions and setpoints read over the bus), and from ex07, ex09 and ex10 --view. The
# view must not change the results: each exercise's data.csv is byte-identical and its
# summary's results equal with and without --view, paced (--view-speed: ex09 at real
# time, ex10 at 20x) or not. Paced, a run lasts at least its simulated time / speed and
# the window draws many frames of it (unpaced, a quick run shows a frame or two). With no
# display ex09 --view prints one line and goes on. No xvfb-run here is a failure, not a
# skip: scripts/install-deps.sh installs it.
# The mouse and the R key: xdotool plays real X input events at dofbox-view's window
# (tests/cli/view_input.bash); dofbox-view prints the camera it ended with.
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
PY=$("$SRC/scripts/python_with_matplotlib.sh")
command -v xvfb-run >/dev/null \
  || fail "xvfb-run is not installed (scripts/install-deps.sh installs xvfb): the live view cannot be tested"
ROBOT=$SRC/data/robots/inchworm.toml
GAIT=$SRC/data/gaits/inchworm_wave.toml

not_blank() {  # PNG WHAT: the sky's corner pixel is not the whole picture
  "$PY" - "$1" "$2" <<'PY'
import sys
import matplotlib.image as mpimg
path, what = sys.argv[1], sys.argv[2]
img = mpimg.imread(path)[:, :, :3]
corner = img[0, 0]
unlike = (abs(img - corner).max(axis=2) > 16 / 255).mean()
print(f"{what}: {img.shape[1]} x {img.shape[0]}, sd {img.std():.3f}, {100 * unlike:.0f} % unlike the corner")
assert img.shape[:2] == (540, 960), (what, img.shape)
assert img.std() > 0.04 and unlike > 0.05, (what, img.std(), unlike)  # blank: 0
PY
}

# Usage errors: one line, exit 2.
for bad in "" "--robot $ROBOT --frames 3" "--robot $ROBOT --port /dev/null --gait $GAIT" "--robot /nonexistent.toml"; do
  rc=0
  # shellcheck disable=SC2086
  "$BIN/dofbox-view" $bad > "$tmp/usage.out" 2> "$tmp/usage.err" || rc=$?
  [ "$rc" -eq 2 ] && [ "$(wc -l < "$tmp/usage.err")" -eq 1 ] \
    || fail "dofbox-view $bad: want exit 2 and one line, got $rc: $(cat "$tmp/usage.err")"
done
"$BIN/dofbox-view" --version | grep -q "^dofbox-view (dofbox " || fail "dofbox-view --version"

# The simulated robot walking its gait.
xvfb-run -a -s "-screen 0 1280x1024x24" "$BIN/dofbox-view" --robot "$ROBOT" --gait "$GAIT" \
  --screenshot "$tmp/sim.png" --frames 20 > "$tmp/sim.txt" 2>&1 || { cat "$tmp/sim.txt"; fail "dofbox-view (simulated)"; }
cat "$tmp/sim.txt"
grep -q "^view: 20 frames drawn" "$tmp/sim.txt" || fail "dofbox-view (simulated): want 20 frames drawn"
not_blank "$tmp/sim.png" "dofbox-view, simulated"

# A robot behind a port: dofbox-sim --robot through its pseudo-terminal.
start_sim --robot "$ROBOT"
xvfb-run -a -s "-screen 0 1280x1024x24" "$BIN/dofbox-view" --robot "$ROBOT" --port "$tmp/bench" \
  --screenshot "$tmp/port.png" --seconds 2 > "$tmp/port.txt" 2>&1 || { cat "$tmp/port.txt"; fail "dofbox-view --port"; }
cat "$tmp/port.txt"
grep -q "^bus: [1-9][0-9]* cycles" "$tmp/port.txt" || fail "dofbox-view --port: no bus cycles"
not_blank "$tmp/port.png" "dofbox-view --port (dofbox-sim --robot)"
stop_sim

same_results() {  # WITH_DIR WITHOUT_DIR WHAT: data.csv byte-identical, summary results equal
  cmp "$1/data.csv" "$2/data.csv" || fail "$3: data.csv differs with --view"
  "$PY" - "$1/summary.json" "$2/summary.json" "$3" <<'PY'
import json, sys
a, b = (json.load(open(p))["results"] for p in sys.argv[1:3])
assert a == b, (sys.argv[3], a, b)
print(f"{sys.argv[3]}: data.csv identical, {len(a)} results equal with and without --view")
PY
}
frames_drawn() { sed -n 's/^view: \([0-9]*\) frames drawn.*/\1/p' "$1"; }
now_s() { date +%s.%N; }

# --view-speed: 0 (unpaced) or 0.05 .. 100, refused in one line otherwise.
for bad in 0.01 -1 200 fast; do
  rc=0
  "$BIN/ex09_gait_control" --view-speed "$bad" --quick --yes --out "$tmp/bad" > "$tmp/bad.out" 2> "$tmp/bad.err" || rc=$?
  [ "$rc" -eq 2 ] && [ "$(wc -l < "$tmp/bad.err")" -eq 1 ] && grep -q -- "--view-speed" "$tmp/bad.err" \
    || fail "ex09 --view-speed $bad: want exit 2 and one line naming the option, got $rc: $(cat "$tmp/bad.err")"
done

# ex09 with the live view of the simulated robot, paced at real time (the default), and
# unpaced (--view-speed 0); the same run without the view.
RUN9="--quick --yes --no-video --run forward:1"
t0=$(now_s)
# shellcheck disable=SC2086
xvfb-run -a -s "-screen 0 1280x1024x24" "$BIN/ex09_gait_control" $RUN9 --view \
  --view-screenshot "$tmp/ex09.png" --out "$tmp/with" > "$tmp/ex09.txt" 2>&1 \
  || { cat "$tmp/ex09.txt"; fail "ex09 --view"; }
t1=$(now_s)
grep "^view:" "$tmp/ex09.txt"
grep -q "^view: window open.*1 x real time" "$tmp/ex09.txt" || fail "ex09 --view: not paced at real time by default"
not_blank "$tmp/ex09.png" "ex09_gait_control --view"
# shellcheck disable=SC2086
xvfb-run -a -s "-screen 0 1280x1024x24" "$BIN/ex09_gait_control" $RUN9 --view --view-speed 0 \
  --out "$tmp/unpaced" > "$tmp/ex09u.txt" 2>&1 || { cat "$tmp/ex09u.txt"; fail "ex09 --view --view-speed 0"; }
grep "^view:" "$tmp/ex09u.txt"
# shellcheck disable=SC2086
"$BIN/ex09_gait_control" $RUN9 --out "$tmp/without" > "$tmp/plain.txt" 2>&1 \
  || { cat "$tmp/plain.txt"; fail "ex09 without --view"; }
same_results "$tmp/with/ex09_gait_control" "$tmp/without/ex09_gait_control" "ex09, paced view"
same_results "$tmp/unpaced/ex09_gait_control" "$tmp/without/ex09_gait_control" "ex09, unpaced view"
"$PY" - "$tmp/with/ex09_gait_control/data.csv" "$t0" "$t1" "$(frames_drawn "$tmp/ex09.txt")" \
  "$(frames_drawn "$tmp/ex09u.txt")" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
tkey = next(k for k in rows[0] if k.startswith("time"))
simulated = float(rows[-1][tkey]) - float(rows[0][tkey])
wall = float(sys.argv[3]) - float(sys.argv[2])
paced, unpaced = int(sys.argv[4]), int(sys.argv[5])
print(f"ex09 forward:1: {simulated:.2f} s simulated in {wall:.2f} s of wall time with the paced view; "
      f"frames drawn: {paced} paced, {unpaced} unpaced")
assert wall >= simulated, ("the paced run went faster than real time", wall, simulated)
# The window draws at most 30 frames/s; llvmpipe under Xvfb on a loaded 2-core machine
# managed 13-22, 2.5 under ctest -j2 beside other builds. At least 3 per simulated second
# shows the walk (unpaced: one or two frames in all).
assert paced >= 3 * simulated, ("too few frames of a paced run", paced, simulated)
assert paced > unpaced, (paced, unpaced)
PY

# Slow motion (0.25 x): the physics of every bus transaction is held 4 x its wire time
# while the exercise waits for the reply; no transaction may time out (a retry would
# move the simulated clock and change data.csv).
RUNS="--quick --yes --no-video --run forward:0.25"
# shellcheck disable=SC2086
xvfb-run -a -s "-screen 0 1280x1024x24" "$BIN/ex09_gait_control" $RUNS --view --view-speed 0.25 \
  --out "$tmp/slow" > "$tmp/ex09s.txt" 2>&1 || { cat "$tmp/ex09s.txt"; fail "ex09 --view --view-speed 0.25"; }
grep "^view:" "$tmp/ex09s.txt"
# shellcheck disable=SC2086
"$BIN/ex09_gait_control" $RUNS --out "$tmp/slow_without" > "$tmp/ex09sp.txt" 2>&1 \
  || { cat "$tmp/ex09sp.txt"; fail "ex09 --run forward:0.25 without --view"; }
same_results "$tmp/slow/ex09_gait_control" "$tmp/slow_without/ex09_gait_control" "ex09, view at 0.25x"

# ex07: the design in its zero pose (--yes: the window does not wait for Q).
xvfb-run -a -s "-screen 0 1280x1024x24" "$BIN/ex07_robot_design" --quick --yes --view \
  --view-screenshot "$tmp/ex07.png" --out "$tmp/with" > "$tmp/ex07.txt" 2>&1 \
  || { cat "$tmp/ex07.txt"; fail "ex07 --view"; }
grep "^view:" "$tmp/ex07.txt"
not_blank "$tmp/ex07.png" "ex07_robot_design --view"
"$BIN/ex07_robot_design" --quick --yes --out "$tmp/without" > "$tmp/ex07p.txt" 2>&1 \
  || { cat "$tmp/ex07p.txt"; fail "ex07 without --view"; }
same_results "$tmp/with/ex07_robot_design" "$tmp/without/ex07_robot_design" "ex07"

# ex10 --quick, paced at 20x real time (its three walks are ~2 min of simulated time).
t0=$(now_s)
xvfb-run -a -s "-screen 0 1280x1024x24" "$BIN/ex10_robot_speed" --quick --yes --no-video --view --view-speed 20 \
  --view-screenshot "$tmp/ex10.png" --out "$tmp/with" > "$tmp/ex10.txt" 2>&1 \
  || { cat "$tmp/ex10.txt"; fail "ex10 --view --view-speed 20"; }
t1=$(now_s)
grep "^view:" "$tmp/ex10.txt"
not_blank "$tmp/ex10.png" "ex10_robot_speed --view"
"$BIN/ex10_robot_speed" --quick --yes --no-video --out "$tmp/without" > "$tmp/ex10p.txt" 2>&1 \
  || { cat "$tmp/ex10p.txt"; fail "ex10 without --view"; }
same_results "$tmp/with/ex10_robot_speed" "$tmp/without/ex10_robot_speed" "ex10, view at 20x"
"$PY" - "$tmp/with/ex10_robot_speed/data.csv" "$t0" "$t1" "$(frames_drawn "$tmp/ex10.txt")" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
tkey = next(k for k in rows[0] if k.startswith("time"))
# Each run's time starts at 0: their spans add up to less than the whole simulated run.
spans = {}
for r in rows:
    spans[r["run"]] = max(spans.get(r["run"], 0.0), float(r[tkey]))
simulated = sum(spans.values())
wall, frames = float(sys.argv[3]) - float(sys.argv[2]), int(sys.argv[4])
print(f"ex10 --quick: >= {simulated:.1f} s simulated in {wall:.1f} s of wall time at 20x; {frames} frames drawn")
assert wall >= simulated / 20, ("faster than 20x real time", wall, simulated)
assert frames >= 2 * simulated / 20 * 5, ("too few frames", frames)
PY

# Mouse and keys: a drag to the right turns the view (azimuth down from 120 deg), the
# wheel zooms in (distance down), R frames the robot again (azimuth 120, elevation -25,
# the distance of the framing).
command -v xdotool >/dev/null || fail "xdotool is not installed (scripts/install-deps.sh installs it)"
for mode in drag reset; do
  xvfb-run -a -s "-screen 0 1280x1024x24" bash "$SRC/tests/cli/view_input.bash" "$BIN" "$ROBOT" "$GAIT" "$mode"     "$tmp/input_$mode.txt" || { cat "$tmp/input_$mode.txt"; fail "dofbox-view with mouse and keys ($mode)"; }
  grep "^camera:" "$tmp/input_$mode.txt" || fail "dofbox-view ($mode) printed no camera line"
done
"$PY" - "$tmp/input_drag.txt" "$tmp/input_reset.txt" <<'PY'
import re, sys
def camera(path):
    m = re.search(r"^camera: azimuth (\S+) deg, elevation (\S+) deg, distance (\S+) m", open(path).read(), re.M)
    assert m, path
    return [float(v) for v in m.groups()]
drag, reset = camera(sys.argv[1]), camera(sys.argv[2])
print(f"after a drag and the wheel: {drag}; and then R: {reset}")
assert drag[0] < 120.0 - 10.0, ("the drag did not turn the view", drag)
assert drag[2] < 0.9 * reset[2], ("the wheel did not zoom in", drag, reset)
assert reset[0] == 120.0 and reset[1] == -25.0, ("R did not reset the camera", reset)
PY

# No display: one line, the exercise goes on and writes its results.
env -u DISPLAY -u WAYLAND_DISPLAY "$BIN/ex09_gait_control" --quick --yes --no-video --view --run forward:1 \
  --out "$tmp/nodisplay" > "$tmp/nod.txt" 2>&1 || { cat "$tmp/nod.txt"; fail "ex09 --view without a display"; }
[ "$(grep -c '^view: no window' "$tmp/nod.txt")" -eq 1 ] || { cat "$tmp/nod.txt"; fail "want one 'view: no window' line"; }
[ -s "$tmp/nodisplay/ex09_gait_control/data.csv" ] || fail "ex09 --view without a display wrote no data.csv"
echo "live view: ok"
