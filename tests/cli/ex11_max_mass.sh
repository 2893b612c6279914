#!/usr/bin/env bash
# ex11 --quick on the simulated robot: the maximum mass is within its binding predicted
# bound plus the sweep's resolution, the bounds recomputed from the parameters, the
# sweep monotone, the robot advanced, status ok, the plot renders.
set -euo pipefail
BIN=$1
SRC=$2
source "$SRC/tests/cli/skips.bash"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
"$BIN/ex11_max_mass" --quick --yes --no-video --out "$OUT" > "$OUT/ex11.txt"
grep -q "maximum mass moved" "$OUT/ex11.txt"
grep -q "^binding: " "$OUT/ex11.txt"
tail -n 1 "$OUT/ex11.txt" | grep -q "result: ok"
python3 - "$OUT/ex11_max_mass" <<'PY'
import csv, json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
r, p = s["results"], s["parameters"]
assert s["status"] == "ok", s.get("suspect_reasons")
m, res = r["max_mass"]["value"], r["resolution"]["value"]
assert m > 0, r["max_mass"]
traction = p["robot_mass_kg"] * p["robot_friction"] / p["payload_friction"]
assert abs(r["traction_bound_mass"]["value"] - traction) < 1e-9
lever = p["min_speed_m_s"] * p["period_s"] / p["joint_travel_rad"]
torque = p["torque_rating_Nm"] / lever / (p["payload_friction"] * 9.81)
assert abs(r["torque_bound_mass"]["value"] - torque) < 1e-6 * torque, (r["torque_bound_mass"], torque)
binding = min(traction, torque)
assert p["binding_bound"] == ("traction" if traction <= torque else "torque")
assert m <= binding + res, (m, binding, res)
assert r["first_unmoved_mass"]["value"] > m
assert r["monotone"]["value"] == 1 and r["robot_advanced"]["value"] == 1
rows = list(csv.DictReader(open(sys.argv[1] + "/data.csv")))
light = min(rows, key=lambda row: float(row["mass_kg"]))
assert float(light["moved"]) == 1.0, light
assert float(light["payload_mean_speed_m_per_s"]) >= p["min_speed_m_s"], light
PY
if PY=$("$SRC/scripts/python_with_matplotlib.sh" 2>/dev/null); then
  "$PY" "$SRC/scripts/plot_ex11.py" "$OUT/ex11_max_mass" > /dev/null
  test -s "$OUT/ex11_max_mass/figures/max_mass.png"
else
  skip_check "the plot scripts" "no Python with matplotlib (scripts/python_with_matplotlib.sh)"
fi
finish_checks
echo "ex11 CLI: ok"
