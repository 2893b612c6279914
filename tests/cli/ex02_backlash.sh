#!/usr/bin/env bash
# ex02_backlash end to end on the simulated bench (--quick --yes): the summary's
# backlash per module against the simulation's ground truth (the mean of the eccentric
# gear's backlash over the positions measured, within 3.5 sd of a mean of 3 values of
# sd u = sqrt(2) 0.33 mm / 200 mm), data.mat read back with scipy against data.csv,
# --all-modules, plausibility ok, and both plot scripts (Python, Octave when installed).
#   bash tests/cli/ex02_backlash.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
source "$src/tests/cli/skips.bash"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/dofbox-ex02-XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
python="$("$src/scripts/python_with_matplotlib.sh")"

"$bin/ex02_backlash" --quick --yes --seed 3 --out "$tmp/one" > "$tmp/one.log"
grep -q "Step 3: Module 0x10: position 1/3: -60 deg." "$tmp/one.log"
grep -q "ruler reads" "$tmp/one.log"
"$bin/ex02_backlash" --quick --yes --seed 3 --all-modules --out "$tmp/all" > "$tmp/all.log"

check='
import json, sys
from pathlib import Path
import numpy as np
sys.path.insert(0, sys.argv[2])
import plot_common as pc
folder, modules = Path(sys.argv[1]), int(sys.argv[3])
s = json.load(open(folder / "summary.json"))
assert s["provenance"]["status"] == "complete", s["provenance"]
r = s["results"]
mean = np.atleast_1d(r["backlash_mean_rad"]["value"])
truth = np.atleast_1d(r["ground_truth_backlash_rad"]["value"])
sd = np.atleast_1d(r["backlash_sd_rad"]["value"])
res = r["ruler_resolution_rad"]["value"]
assert len(mean) == len(truth) == modules, (mean, truth)
assert abs(res - 0.5e-3 / 0.20) < 1e-15, res
u = r["backlash_reading_sd_rad"]["value"]
assert abs(u - np.sqrt(2 * (0.5e-3 ** 2 / 12 + 0.3e-3 ** 2)) / 0.20) < 1e-12, u
over = np.atleast_1d(r["truth_backlash_mean_over_positions_rad"]["value"])
err = np.abs(mean - over)
print("backlash [mrad]", np.round(mean * 1e3, 2), "true over the positions", np.round(over * 1e3, 2),
      "(b0", np.round(truth * 1e3, 2), ") sd", np.round(sd * 1e3, 2))
assert np.all(err <= 3.5 * u / np.sqrt(3)), f"mean off the truth by {err} rad > 3.5 u / sqrt(3)"
e = np.atleast_1d(r["truth_backlash_eccentricity"]["value"])
assert np.all((0.1 <= e) & (e <= 0.3)), e
assert s["status"] == "ok", s["suspect_reasons"]
# data.csv against data.mat (scipy)
header, csv = pc.load_csv(folder)
mat = pc.load_mat(folder)
for name in header:
    assert np.array_equal(csv[name], np.atleast_1d(mat[name])), name
assert len(csv["backlash_rad"]) == 3 * modules
b = (csv["displacement_plus_m"] - csv["displacement_minus_m"]) / 0.20
assert np.allclose(b, csv["backlash_rad"], rtol=0, atol=1e-15)
assert mat["units"]["backlash_rad"] == "rad" and mat["exercise"] == "ex02_backlash"
if modules > 1:
    assert len(set(np.round(truth, 6))) == modules, "the simulated modules should differ"
    assert r["backlash_between_modules_sd_rad"]["value"] > res, "modules differ by more than the ruler"
print("ok", folder)
'
"$python" -c "$check" "$tmp/one/ex02_backlash" "$src/scripts" 1
"$python" -c "$check" "$tmp/all/ex02_backlash" "$src/scripts" 6

for run in one all; do
  "$python" "$src/scripts/plot_ex02.py" "$tmp/$run/ex02_backlash"
  for f in backlash_vs_position backlash_bars; do test -s "$tmp/$run/ex02_backlash/figures/$f.png"; done
done
if command -v octave > /dev/null; then
  rm -f "$tmp/all/ex02_backlash/figures/"*.png
  octave --no-gui --quiet --norc --eval "addpath('$src/scripts/octave'); plot_backlash('$tmp/all/ex02_backlash')" < /dev/null > "$tmp/octave.log" 2>&1 \
    || { grep -v "ignoring const execution_exception" "$tmp/octave.log"; echo "octave plot failed"; exit 1; }
  for f in backlash_vs_position backlash_bars; do test -s "$tmp/all/ex02_backlash/figures/${f}_octave.png"; done
else
  skip_check "the Octave plot" "octave not installed"
fi
finish_checks
echo "ex02_backlash: all checks passed"
