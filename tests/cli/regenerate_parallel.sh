#!/usr/bin/env bash
# scripts/regenerate.sh: two kits with --jobs 2 give the same result files as with
# --jobs 1 (same seeds: summary.json without its provenance, data.csv byte for byte);
# the progress lines and the final table; --print-jobs prints one runnable line per kit
# (run one: the same results again, and --table reads its status back); usage errors
# (--kits without a value, unknown options) exit 2 with one line.
set -euo pipefail
BIN=$1
SRC=$2
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
R="$SRC/scripts/regenerate.sh"

# Usage errors: exit 2, one line on stderr naming the option, nothing on stdout.
usage_error() {
  local expect=$1; shift
  set +e
  "$R" "$@" > "$OUT/usage.out" 2> "$OUT/usage.err"
  local rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "regenerate.sh $*: exit $rc, expected 2" >&2; cat "$OUT/usage.err" >&2; exit 1; }
  [ "$(wc -l < "$OUT/usage.err")" -eq 1 ] || { echo "regenerate.sh $*: not one line:" >&2; cat "$OUT/usage.err" >&2; exit 1; }
  grep -q -- "$expect" "$OUT/usage.err" || { echo "regenerate.sh $*: '$expect' not named:" >&2; cat "$OUT/usage.err" >&2; exit 1; }
  [ ! -s "$OUT/usage.out" ]
}
usage_error "--kits" --kits
usage_error "--kits" --out "$OUT/x" --kits
usage_error "--kits '0'" --kits 0
usage_error "--jobs 'two'" --jobs two
usage_error "--jobs" --kits 2 --jobs
usage_error "--bogus" --bogus
usage_error "--kit " --kit 2   # no abbreviations
[ ! -e "$OUT/x" ]

# The same two kits, two exercises at a time and one at a time.
python="$("$SRC/scripts/python_with_matplotlib.sh" 2>/dev/null)" || python=""
plots=(--no-plots)
[ -n "$python" ] && plots=()
"$R" --bin "$BIN" --out "$OUT/j2" --kits 2 --seed 7 --quick --jobs 2 "${plots[@]}" > "$OUT/j2.txt"
"$R" --bin "$BIN" --out "$OUT/j1" --kits 2 --seed 7 --quick --jobs 1 --no-plots > "$OUT/j1.txt"
n=$(ls "$BIN"/ex[0-9][0-9]_* | wc -l)
# Not a terminal: one progress line per finished exercise, then the table.
[ "$(grep -c '| kits [0-9]/2 done, exercises [0-9]*/' "$OUT/j2.txt")" -eq $((2 * n)) ]
grep -q "^kit  seed  ex01" "$OUT/j2.txt"
grep -q "^01   7  *ok " "$OUT/j2.txt"
grep -q "^02   107  *ok " "$OUT/j2.txt"
# Every exercise of both kits is "ok": a suspect result is a plausibility check that
# failed, and no exercise of the simulated bench is expected to fail one.
for f in "$OUT/j2.txt" "$OUT/j1.txt"; do
  line=$(grep "^total: " "$f")
  [ "$line" = "total: $((2 * n)) ok" ] || { cat "$f" >&2; echo "expected all $((2 * n)) exercises ok: $line" >&2; exit 1; }
done
[ "$(grep '^total: ' "$OUT/j1.txt")" = "$(grep '^total: ' "$OUT/j2.txt")" ] || { echo "--jobs 1 and 2 differ in status" >&2; exit 1; }

compare() {  # compare FOLDER_A FOLDER_B: every exercise's results must match
  python3 - "$1" "$2" <<'PY'
import filecmp, json, sys
from pathlib import Path
a, b = Path(sys.argv[1]), Path(sys.argv[2])
def load(p, root):
    s = json.loads((p / "summary.json").read_text())
    s.pop("provenance")  # date, command line
    return json.loads(json.dumps(s).replace(str(root), "<kit>"))  # input paths name the kit folder
folders = sorted(p.parent for p in a.glob("ex*/summary.json"))
assert len(folders) >= 11, f"{a}: only {len(folders)} result folders"
bad = []
for fa in folders:
    fb = b / fa.name
    if load(fa, a) != load(fb, b):
        bad.append(f"{fa.name}/summary.json")
    if not filecmp.cmp(fa / "data.csv", fb / "data.csv", shallow=False):
        bad.append(f"{fa.name}/data.csv")
if bad:
    sys.exit(f"{a} and {b} differ: {', '.join(bad)}")
print(f"{a.name}: {len(folders)} exercises identical")
PY
}
compare "$OUT/j2/kit-01" "$OUT/j1/kit-01"
compare "$OUT/j2/kit-02" "$OUT/j1/kit-02"
# The seeds differ from kit to kit, so do the results.
# (set -e does not stop at a command inverted with "!": the test says so itself.)
if cmp -s "$OUT/j1/kit-01/ex01_reducer_efficiency/data.csv" "$OUT/j1/kit-02/ex01_reducer_efficiency/data.csv"; then
  echo "kits 1 and 2 (seeds 7 and 107) gave the same ex01 data.csv" >&2; exit 1
fi
if [ -n "$python" ]; then
  # Every exercise's figures were drawn (through scripts/plot_server.py).
  for d in "$OUT"/j2/kit-0[12]/ex[0-9][0-9]_*/; do
    [ ! -f "$SRC/scripts/plot_$(basename "$d" | cut -c1-4).py" ] || ls "$d"figures/*.png > /dev/null
  done
fi

# --print-jobs: one self-contained line per kit, absolute paths, the kit's seed and folder.
(cd / && "$R" --bin "$BIN" --out "$OUT/pj" --kits 2 --seed 7 --quick --no-plots --jobs 2 --print-jobs) > "$OUT/jobs.txt"
[ "$(wc -l < "$OUT/jobs.txt")" -eq 2 ]
grep -q -- "^$SRC/scripts/regenerate.sh --bin $BIN --out $OUT/pj/kit-01 --seed 7 --quick --no-plots --jobs 2$" "$OUT/jobs.txt"
grep -q -- "--out $OUT/pj/kit-02 --seed 107 " "$OUT/jobs.txt"
[ ! -e "$OUT/pj" ]   # printing runs nothing
# Run kit 2's line from elsewhere, as a job array or GNU parallel on another machine would.
(cd / && bash -c "$(sed -n 2p "$OUT/jobs.txt")") > "$OUT/pj.txt"
compare "$OUT/pj/kit-02" "$OUT/j1/kit-02"
# The table of what ran: kit 2 ok, kit 1 not run (exit 1).
set +e
"$R" --out "$OUT/pj" --kits 2 --seed 7 --table > "$OUT/table.txt"
rc=$?
set -e
[ "$rc" -eq 1 ]
grep -q "^02   107  *ok " "$OUT/table.txt"
grep -q "^01   7  *- " "$OUT/table.txt"
grep -q "not run" "$OUT/table.txt"
echo "regenerate parallel: ok"
