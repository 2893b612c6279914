#!/usr/bin/env bash
# ex11 --quick on the simulated robot: the maximum mass agrees with its own equation
# (m_eq = F_push_max / (mu_payload g)) within the stated tolerance, the contact force at
# the lightest mass is >= 1 N, the plot renders.
set -euo pipefail
BIN=$1
SRC=$2
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
"$BIN/ex11_max_mass" --quick --yes --out "$OUT" > "$OUT/ex11.txt"
grep -q "maximum mass moved" "$OUT/ex11.txt"
python3 - "$OUT/ex11_max_mass" <<'PY'
import csv, json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
r, p = s["results"], s["parameters"]
m, meq, tol = r["max_mass"]["value"], r["equation_mass"]["value"], r["equation_tolerance"]["value"]
assert m > 0, r["max_mass"]
assert abs(m - meq) <= tol * meq, (m, meq, tol)
assert abs(meq - r["push_force_max"]["value"] / (p["payload_friction"] * 9.81)) < 1e-9
assert r["first_unmoved_mass"]["value"] > m
assert r["contact_force_light"]["value"] >= 1.0, r["contact_force_light"]
rows = list(csv.DictReader(open(sys.argv[1] + "/data.csv")))
light = min(rows, key=lambda row: float(row["mass_kg"]))
assert float(light["contact_force_mean_N"]) >= 1.0, light
assert float(light["moved"]) == 1.0, light
PY
if PY=$("$SRC/scripts/python_with_matplotlib.sh" 2>/dev/null); then
  "$PY" "$SRC/scripts/plot_ex11.py" "$OUT/ex11_max_mass" > /dev/null
  test -s "$OUT/ex11_max_mass/figures/max_mass.png"
fi
echo "ex11 CLI: ok"
