#!/usr/bin/env bash
# scripts/make_gaits.py: the shipped gaits are what the script writes (--check passes on
# the checkout, --out writes the same bytes), and --check names a file that was edited by
# hand and exits 1. (That the gaits load, walk and stay within the rating is tested by the
# robot tests and ex08.)
set -euo pipefail
BIN=$1
SRC=$2
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
PY=$("$SRC/scripts/python_with_matplotlib.sh")

"$PY" "$SRC/scripts/make_gaits.py" --check

"$PY" "$SRC/scripts/make_gaits.py" --out "$OUT" > "$OUT/write.out"
grep -q "inchworm_wave.toml" "$OUT/write.out"
grep -q "dog_walk.toml" "$OUT/write.out"
cmp "$OUT/inchworm_wave.toml" "$SRC/data/gaits/inchworm_wave.toml"
cmp "$OUT/dog_walk.toml" "$SRC/data/gaits/dog_walk.toml"

# A hand edit (one angle changed) is caught, with the file named.
sed -i '0,/^m3 = /s/^m3 = .*/m3 = 1.23/' "$OUT/inchworm_wave.toml"
set +e
"$PY" "$SRC/scripts/make_gaits.py" --check --out "$OUT" > /dev/null 2> "$OUT/check.err"
rc=$?
set -e
[ "$rc" -eq 1 ] || { echo "make_gaits.py --check on an edited file: exit $rc, expected 1" >&2; exit 1; }
grep -q "$OUT/inchworm_wave.toml differs" "$OUT/check.err" || { cat "$OUT/check.err" >&2; exit 1; }
if grep -q "dog_walk.toml differs" "$OUT/check.err"; then echo "dog_walk.toml reported but not edited" >&2; exit 1; fi
echo "make_gaits.py: shipped gaits reproduced, a hand edit caught"
