#!/usr/bin/env bash
# ex02 and ex03 in bench mode: each program talks to dofbox-sim over its
# pseudo-terminal and a scripted person (scripted_operator.py) follows the printed
# instructions: fixture actions on the control channel, ruler readings typed in, Enter.
# Both runs must land as bench runs with plausible results and no ground truth.
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
start_sim --speed 4 --no-pace --seed 2
py="$("$SRC/scripts/python_with_matplotlib.sh")"
op="$(dirname "$0")/scripted_operator.py"
for ex in ex02_backlash ex03_resolution; do
  "$py" "$op" "$tmp/ctl" -- "$BIN/$ex" --port "$tmp/bench" --quick --out "$tmp/out" > "$tmp/$ex.log" 2>&1 \
    || { tail -30 "$tmp/$ex.log"; fail "$ex in bench mode"; }
  grep -q "scripted operator:" "$tmp/$ex.log" || fail "$ex: operator summary missing"
done
"$py" - "$tmp/out" "$tmp/bench" <<'PY' || fail "bench-mode summaries"
import json, os, sys
out, port = sys.argv[1:]
for ex in ("ex02_backlash", "ex03_resolution"):
    run = os.path.join(out, ex, "latest")
    assert os.path.islink(run), f"{ex}: no 'latest' bench run"
    s = json.load(open(os.path.join(run, "summary.json")))
    assert s["provenance"]["bench"] == port and s["provenance"]["status"] == "complete", s["provenance"]
    keys = s["results"].keys()
    assert not any("truth" in k for k in keys), f"{ex}: ground truth in a bench run"
    if ex == "ex02_backlash":
        # dofbox-sim's modules have 1.5 deg backlash +/- 30 %: a ruler at 200 mm sees it.
        b = s["results"]["backlash_mean_rad"]["value"]
        b = b[0] if isinstance(b, list) else b
        assert 0.005 < b < 0.08, f"backlash {b} rad is implausible"
    print(f"{ex}: bench run with {len(keys)} results")
PY
grep -E "readings|actions" "$tmp"/ex0*_*.log | sed 's/^/  /'
stop_sim
echo "ex02 and ex03 bench mode through dofbox-sim: ok"
