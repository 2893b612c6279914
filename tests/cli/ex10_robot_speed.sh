#!/usr/bin/env bash
# ex10 --quick on the simulated robot: >= 10 repetitions, mean and sd (n-1) consistent
# with the recorded distances, forwards speed > 0, backwards < 0, plots render.
set -euo pipefail
BIN=$1
SRC=$2
source "$SRC/tests/cli/skips.bash"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
"$BIN/ex10_robot_speed" --quick --yes --no-video --out "$OUT" > "$OUT/ex10.txt"
grep -q "repetitions: mean" "$OUT/ex10.txt"
python3 - "$OUT/ex10_robot_speed" <<'PY'
import csv, json, math, sys
folder = sys.argv[1]
r = json.load(open(folder + "/summary.json"))["results"]
reps = r["repetition_distances"]["value"]
assert len(reps) >= 10, reps
m = sum(reps) / len(reps)
s = math.sqrt(sum((x - m) ** 2 for x in reps) / (len(reps) - 1))
assert abs(m - r["step_mean"]["value"]) < 1e-9, (m, r["step_mean"])
assert abs(s - r["step_sd"]["value"]) < 1e-9, (s, r["step_sd"])
# The per-period distances agree with the recorded trajectory (run 0, CSV).
rows = [row for row in csv.DictReader(open(folder + "/data.csv")) if float(row["run"]) == 0]
end = {}
for row in rows:
    end[round(float(row["periods"]), 6)] = float(row["true_x_m"])
for n in (1, 5, 10):
    assert abs(end[float(n)] - sum(reps[:n])) < 1e-6, (n, end.get(float(n)), sum(reps[:n]))
assert r["forward_speed"]["value"] > 0, r["forward_speed"]
assert r["backward_speed"]["value"] < 0, r["backward_speed"]
assert r["round_trip_speed"]["value"] > 0, r["round_trip_speed"]
assert len(r["distance_measured"]["value"]) == len(r["distance_commanded"]["value"]) > 10
PY
if PY=$("$SRC/scripts/python_with_matplotlib.sh" 2>/dev/null); then
  "$PY" "$SRC/scripts/plot_ex10.py" "$OUT/ex10_robot_speed" > /dev/null
  for f in repetitions speed distance_vs_commanded odometry; do
    test -s "$OUT/ex10_robot_speed/figures/$f.png"
  done
else
  skip_check "the plot scripts" "no Python with matplotlib (scripts/python_with_matplotlib.sh)"
fi
finish_checks
echo "ex10 CLI: ok"
