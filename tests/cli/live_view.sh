#!/usr/bin/env bash
# Issue 11, "Must hold": the live window (GLFW) started under Xvfb, for real. Its
# screenshots (glReadPixels of the window) must not be blank, on the simulated robot,
# against dofbox-sim --robot through its pseudo-terminal (the real-bench road: encoder
# positions and setpoints read over the bus), and from ex09 --view. The view must not
# change the results (ex09 with and without --view: the same displacement), and with
# no display ex09 --view prints one line and goes on. No xvfb-run here is a failure,
# not a skip: scripts/install-deps.sh installs it.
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

# ex09 with the live view of the simulated robot; the same run without it.
xvfb-run -a -s "-screen 0 1280x1024x24" "$BIN/ex09_gait_control" --quick --yes --no-video --view \
  --view-screenshot "$tmp/ex09.png" --run forward:1 --out "$tmp/with" > "$tmp/ex09.txt" 2>&1 \
  || { cat "$tmp/ex09.txt"; fail "ex09 --view"; }
grep "^view:" "$tmp/ex09.txt"
grep -q "^view: [1-9][0-9]* frames drawn" "$tmp/ex09.txt" || fail "ex09 --view drew no frame"
not_blank "$tmp/ex09.png" "ex09_gait_control --view"
"$BIN/ex09_gait_control" --quick --yes --no-video --run forward:1 --out "$tmp/without" > "$tmp/plain.txt" 2>&1 \
  || { cat "$tmp/plain.txt"; fail "ex09 without --view"; }
"$PY" - "$tmp/with/ex09_gait_control/summary.json" "$tmp/without/ex09_gait_control/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p))["results"] for p in sys.argv[1:3])
print(f"displacement with --view {a['displacement']}, without {b['displacement']}")
assert a["displacement"] == b["displacement"] and a["bus_cycles"] == b["bus_cycles"], (a, b)
PY

# No display: one line, the exercise goes on and writes its results.
env -u DISPLAY -u WAYLAND_DISPLAY "$BIN/ex09_gait_control" --quick --yes --no-video --view --run forward:1 \
  --out "$tmp/nodisplay" > "$tmp/nod.txt" 2>&1 || { cat "$tmp/nod.txt"; fail "ex09 --view without a display"; }
[ "$(grep -c '^view: no window' "$tmp/nod.txt")" -eq 1 ] || { cat "$tmp/nod.txt"; fail "want one 'view: no window' line"; }
[ -s "$tmp/nodisplay/ex09_gait_control/data.csv" ] || fail "ex09 --view without a display wrote no data.csv"
echo "live view: ok"
