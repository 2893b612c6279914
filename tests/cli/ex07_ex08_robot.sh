#!/usr/bin/env bash
# ex07 (both designs) and ex08 in --quick mode on the simulated robot: results written,
# key results present and plausible, MJCF exported, plot scripts draw their PNGs.
set -euo pipefail
BIN=$1
SRC=$2
source "$SRC/tests/cli/skips.bash"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
"$BIN/ex07_robot_design" --quick --yes --out "$OUT" > "$OUT/ex07.txt"
grep -q "mass 1.110 kg" "$OUT/ex07.txt"
test -s "$OUT/ex07_robot_design/robot.xml"
grep -q '"joint_count"' "$OUT/ex07_robot_design/summary.json"
"$BIN/ex07_robot_design" --quick --yes --robot "$SRC/data/robots/dog.toml" --out "$OUT/dog" > "$OUT/dog.txt"
grep -q "design dog" "$OUT/dog.txt"
"$BIN/ex08_joint_trajectory" --quick --yes --no-video --out "$OUT" > "$OUT/ex08.txt"
# The shipped gait keeps every joint within the torque rating less its margin
# (data/module.toml), measured and planned, and the two torques agree.
grep -q "within limits: angles yes, speeds yes, torques yes; torques agree yes" "$OUT/ex08.txt" \
  || { cat "$OUT/ex08.txt"; echo "ex08: the shipped gait is not within every limit"; exit 1; }
"$BIN/ex08_joint_trajectory" --quick --yes --no-video --robot "$SRC/data/robots/dog.toml" \
  --gait "$SRC/data/gaits/dog_walk.toml" --out "$OUT/dog" > "$OUT/ex08_dog.txt"
grep -q "within limits: angles yes, speeds yes, torques yes; torques agree yes" "$OUT/ex08_dog.txt" \
  || { cat "$OUT/ex08_dog.txt"; echo "ex08: the dog's shipped gait is not within every limit"; exit 1; }
python3 - "$OUT/ex08_joint_trajectory/summary.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["results"]
# The straight inchworm wave (issue 10) walks ~19 mm per period: more than 10 mm each way.
assert r["displacement_forwards"]["value"] > 0.01, r["displacement_forwards"]
assert r["displacement_backwards"]["value"] < -0.01, r["displacement_backwards"]
PY
if PY=$("$SRC/scripts/python_with_matplotlib.sh" 2>/dev/null); then
  "$PY" "$SRC/scripts/plot_ex07.py" "$OUT/ex07_robot_design" > /dev/null
  "$PY" "$SRC/scripts/plot_ex08.py" "$OUT/ex08_joint_trajectory" > /dev/null
  test -s "$OUT/ex07_robot_design/figures/design_views.png"
  test -s "$OUT/ex08_joint_trajectory/figures/sequence_backwards.png"
else
  skip_check "the plot scripts" "no Python with matplotlib (scripts/python_with_matplotlib.sh)"
fi
finish_checks
echo "ex07/ex08 CLI: ok"
