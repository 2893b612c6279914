#!/usr/bin/env bash
# Issue 11, item 3's last sentence: at a real bench (--port) the video is rendered from
# the encoder readings the exercise read anyway (the robot description posed by them,
# its base placed by contact odometry, resting on the floor), and the distance that base
# moved is compared with what the simulated robot walked. Run here against dofbox-sim --robot through its
# pseudo-terminal: ex09 --port writes video.mp4 (H.264, 960x540, 30 frames/s, lasting
# the run's bench time) and figures/frames.png (not blank); summary.json says
# "video.mp4"; --no-video still skips it.
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
PY=$("$SRC/scripts/python_with_matplotlib.sh")
start_sim --robot "$SRC/data/robots/inchworm.toml"
# --timeout-ms 2000: dofbox-sim --robot computes the robot's physics before it answers, which
# on a loaded 2-core machine (ctest -j2) takes longer than the 50 ms a real translator
# needs; this test is about the bench path, not its timing (timeouts: cli.dofbox_sim_faults).
com_x() { ctl robot | sed -n 's/^ok robot centre_of_mass \([-0-9.e]*\) .*/\1/p'; }
x_before=$(com_x)
"$BIN/ex09_gait_control" --port "$tmp/bench" --timeout-ms 2000 --run forward:3,stop:0.5 --yes --out "$tmp/out" > "$tmp/run.log" 2>&1 \
  || { cat "$tmp/run.log"; fail "ex09 --port through dofbox-sim"; }
x_after=$(com_x)
grep "^video:" "$tmp/run.log"
# The base placed by contact odometry from the encoder readings against what MuJoCo's
# robot behind the port walked, centre of mass against centre of mass (the gait ends
# bent, so the base moved by a different amount). ~19 mm per period, the first period
# blended in. Tolerance 0.5 .. 1.5: the no-slip estimate leaves out the feet's slip
# (ex10 over 27 periods: 0.97; the same gait in-process with its blend-in: 0.90-1.14)
# and this run is short; a wrong sign, or the base held in place (the old +0 mm), fails.
odo_mm=$(sed -n 's/^video: the base placed by contact odometry moved .* (centre of mass \([-+0-9.]*\) mm)$/\1/p' "$tmp/run.log")
[ -n "$odo_mm" ] || fail "no 'the base placed by contact odometry moved' line"
"$PY" - "$x_before" "$x_after" "$odo_mm" <<'PY'
import sys
walked_mm = (float(sys.argv[2]) - float(sys.argv[1])) * 1e3
odo_mm = float(sys.argv[3])
print(f"MuJoCo's robot behind the port: centre of mass {walked_mm:+.1f} mm; encoder-posed {odo_mm:+.1f} mm "
      f"(ratio {odo_mm / walked_mm:.2f})")
assert walked_mm > 20, walked_mm
assert 0.5 < odo_mm / walked_mm < 1.5, (odo_mm, walked_mm)
PY
RUN=$tmp/out/ex09_gait_control/latest
grep -q "^video: rendering [1-9][0-9]* bus cycles of encoder readings" "$tmp/run.log" || fail "no bus cycles kept for the video"
frames=$(sed -n 's/^video: .*video.mp4 (\([0-9]*\) frames.*/\1/p' "$tmp/run.log")
[ -n "$frames" ] || fail "no video line"
probe=$(ffprobe -v error -select_streams v:0 -count_frames \
  -show_entries stream=codec_name,width,height,r_frame_rate,nb_read_frames -show_entries format=duration \
  -of default=nw=1 "$RUN/video.mp4")
"$PY" - "$RUN" "$frames" "$probe" <<'PY'
import csv, json, sys
import matplotlib.image as mpimg
run, frames, probe = sys.argv[1], int(sys.argv[2]), dict(l.split("=", 1) for l in sys.argv[3].split())
assert probe["codec_name"] == "h264" and probe["r_frame_rate"] == "30/1", probe
assert (int(probe["width"]), int(probe["height"])) == (960, 540), probe
assert int(probe["nb_read_frames"]) == frames, (probe, frames)
rows = list(csv.DictReader(open(run + "/data.csv")))
tkey = next(k for k in rows[0] if k.startswith("time"))
span = float(rows[-1][tkey]) - float(rows[0][tkey])
print(f"video {frames} frames = {frames / 30:.2f} s; run's logged bench time {span:.2f} s")
# A stall of the bus longer than a frame (a loaded machine: dofbox-sim computing physics
# before it answers) is not filled with repeated frames (RobotVideo goes on from the
# present), so a loaded run may lose a few: 6.27 s of video for 6.48 s under ctest -j2.
assert frames / 30 >= 0.9 * span - 0.2 and frames / 30 < span + 3.0, (frames / 30, span)
assert json.load(open(run + "/summary.json"))["parameters"]["video"] == "video.mp4"
img = mpimg.imread(run + "/figures/frames.png")[:, :, :3]
assert img.shape[1] > 1000 and img.std() > 0.05, (img.shape, img.std())
PY
"$BIN/ex09_gait_control" --port "$tmp/bench" --timeout-ms 2000 --run forward:1 --yes --no-video --out "$tmp/out" > "$tmp/nov.log" 2>&1 \
  || { cat "$tmp/nov.log"; fail "ex09 --port --no-video"; }
[ ! -e "$tmp/out/ex09_gait_control/latest/video.mp4" ] || fail "--no-video at a bench wrote video.mp4"
stop_sim
echo "video at a bench from encoder readings: ok"
