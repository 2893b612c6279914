#!/usr/bin/env bash
# Run inside an X server by cli.live_view (xvfb-run): opens dofbox-view on the simulated
# robot for 6 s and plays the mouse and keys at it with xdotool (real X input events
# through XTEST, as a person's): a left drag 360 px to the right, three wheel-ups, and
# with MODE "reset" then R. dofbox-view prints its final camera (azimuth, elevation,
# distance) on its last lines, which the caller checks.
#
#   view_input.bash BIN ROBOT GAIT MODE(drag|reset) OUT
set -euo pipefail
bin=$1 robot=$2 gait=$3 mode=$4 out=$5
"$bin/dofbox-view" --robot "$robot" --gait "$gait" --seconds 6 > "$out" 2>&1 &
view=$!
window=""
for _ in $(seq 100); do
  window=$(xdotool search --name "^dofbox-view" 2>/dev/null | head -1 || true)
  [ -n "$window" ] && break
  sleep 0.1
done
[ -n "$window" ] || { kill "$view" 2>/dev/null; echo "view_input: no dofbox-view window appeared" >&2; exit 1; }
sleep 1.5  # the first frames (GL context on llvmpipe)
# The drag in one burst: press, two motions and the release reach the window in one
# glfwPollEvents, as when a slow frame (a loaded machine) holds them back. The window
# must follow the events' own positions (robot_view_window.cpp: before, it anchored the
# drag where the pointer already was and the burst turned the view by 0 deg).
xdotool mousemove --window "$window" 300 270 mousedown 1 mousemove --window "$window" 480 285 \
  mousemove --window "$window" 660 300 mouseup 1
sleep 0.2
for _ in 1 2 3; do xdotool click 4; sleep 0.1; done
if [ "$mode" = reset ]; then
  sleep 0.3
  xdotool windowfocus --sync "$window" 2>/dev/null || true
  xdotool key r
fi
wait "$view"
