#!/usr/bin/env bash
# ex03_resolution end to end on the simulated bench (--quick --yes): the summary's
# spreads against the simulation's ground truth (encoder repeats to the count, pot
# spread ~ its 0.6 LSB rms noise plus rounding, pot - encoder = pot offset + half the
# backlash), data.mat read back with scipy against data.csv, both plot scripts.
#   bash tests/cli/ex03_resolution.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
source "$src/tests/cli/skips.bash"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/dofbox-ex03-XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
python="$("$src/scripts/python_with_matplotlib.sh")"

"$bin/ex03_resolution" --quick --yes --seed 5 --out "$tmp" > "$tmp/run.log"
grep -q "Theoretical encoder resolution: 2 pi / (16 counts x 192) = 2.0453 mrad = 0.1172 deg" "$tmp/run.log"
folder="$tmp/ex03_resolution"

"$python" - "$folder" "$src/scripts" <<'PY'
import json, sys
from pathlib import Path
import numpy as np
sys.path.insert(0, sys.argv[2])
import plot_common as pc
folder = Path(sys.argv[1])
s = json.load(open(folder / "summary.json"))
assert s["provenance"]["status"] == "complete"
r = {k: np.atleast_1d(v["value"]).astype(float) for k, v in s["results"].items()}
count, lsb = r["encoder_resolution_rad"][0], r["pot_resolution_rad"][0]
assert abs(count - 2 * np.pi / 3072) < 1e-15 and abs(lsb - 300 / 1024 * np.pi / 180) < 1e-9
assert abs(r["ground_truth_pot_noise_rms_rad"][0] - 0.6 * lsb) < 1e-6
obstacle, offset = r["ground_truth_obstacle_rad"], r["ground_truth_pot_offset_rad"][0]
backlash = r["truth_backlash_at_obstacle_rad"]  # at each obstacle: the gear is eccentric (data/module.toml)
assert len(backlash) == 3 and np.all(np.abs(backlash / r["ground_truth_backlash_rad"][0] - 1) <= 0.3 + 1e-12)
assert s["status"] == "ok", s["suspect_reasons"]
zero = r["ground_truth_zero_output_rad"][0] + r["ground_truth_zero_gap_rad"][0]
print("encoder sd [counts]", np.round(r["encoder_sd_rad"] / count, 3), " pot sd [LSB]", np.round(r["pot_sd_rad"] / lsb, 3),
      " pooled pot sd [LSB]", np.round(r["pot_pooled_sd_rad"] / lsb, 3))
assert np.all(r["encoder_sd_rad"] <= count / 2), "encoder repeats to within its quantisation"
assert 0.3 * lsb < r["pot_pooled_sd_rad"][0] < 1.1 * lsb, "pot spread ~ sqrt(0.6^2 + 1/12) = 0.67 LSB"
assert np.all(np.abs(r["encoder_mean_rad"] - (obstacle - zero - backlash / 2)) <= count)
assert np.all(np.abs(r["pot_mean_rad"] - (obstacle + offset)) <= lsb)
expected = offset + np.mean(backlash) / 2 + zero
assert abs(r["pot_minus_encoder_all_mean_rad"][0] - expected) <= lsb + count, (r["pot_minus_encoder_all_mean_rad"], expected)
header, csv = pc.load_csv(folder)
mat = pc.load_mat(folder)
assert header == ["obstacle_index", "repetition", "obstacle_nominal_rad", "encoder_rad", "pot_rad"], header
for name in header:
    assert np.array_equal(csv[name], np.atleast_1d(mat[name])), name
assert len(csv["pot_rad"]) == 12
# Readings are whole counts / LSBs of the registers.
assert np.allclose(csv["encoder_rad"] / count, np.round(csv["encoder_rad"] / count), atol=1e-6)
print("ok", folder)
PY

"$python" "$src/scripts/plot_ex03.py" "$folder"
for f in pot_vs_encoder spread; do test -s "$folder/figures/$f.png"; done
if command -v octave > /dev/null; then
  rm -f "$folder/figures/"*.png
  octave --no-gui --quiet --norc --eval "addpath('$src/scripts/octave'); plot_resolution('$folder')" < /dev/null > "$tmp/octave.log" 2>&1 \
    || { grep -v "ignoring const execution_exception" "$tmp/octave.log"; echo "octave plot failed"; exit 1; }
  for f in pot_vs_encoder spread; do test -s "$folder/figures/${f}_octave.png"; done
else
  skip_check "the Octave plot" "octave not installed"
fi
finish_checks
echo "ex03_resolution: all checks passed"
