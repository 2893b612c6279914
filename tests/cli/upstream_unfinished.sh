#!/usr/bin/env bash
# An upstream result whose status is failed or interrupted lacks some of its results: the
# chain passes over it (ex05 takes the older complete ex01 run), and named explicitly with
# --from PATH it is used and the new run is suspect, saying why.
set -euo pipefail
bin="$1"; src="$2"
out="$(mktemp -d)"; trap 'rm -rf "$out"' EXIT
py="$("$src/scripts/python_with_matplotlib.sh")"
"$bin/ex01_reducer_efficiency" --quick --yes --out "$out/complete" > "$out/ex01.log" 2>&1 || { cat "$out/ex01.log"; exit 1; }
# The same run as a bench run that failed at its end (a later date: the newest).
mkdir -p "$out/complete/ex01_reducer_efficiency/runs/20991231T000000Z"
failed="$out/complete/ex01_reducer_efficiency/runs/20991231T000000Z/summary.json"
"$py" - "$out/complete/ex01_reducer_efficiency/summary.json" "$failed" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["provenance"].update(status="failed", status_reason="end of input while asking for: Mass in place (Enter)",
                       bench="/dev/ttyUSB0", date="2099-12-31T00:00:00Z")
s["status"] = "failed"
json.dump(s, open(sys.argv[2], "w"))
PY
"$bin/ex05_pd_design" --out "$out/complete" > "$out/default.log" 2>&1 || { cat "$out/default.log"; exit 1; }
grep -q "input: ex01_reducer_efficiency: $out/complete/ex01_reducer_efficiency/summary.json" "$out/default.log" \
  || { cat "$out/default.log"; echo "the newest run (failed) was not passed over"; exit 1; }
"$bin/ex05_pd_design" --out "$out/complete" --from "$failed" > "$out/named.log" 2> "$out/named.err" \
  || { cat "$out/named.log" "$out/named.err"; exit 1; }
grep -q "status failed" "$out/named.log" || { cat "$out/named.log"; echo "the named run's status is not shown"; exit 1; }
grep -q "this run will be suspect" "$out/named.err" || { cat "$out/named.err"; echo "no warning"; exit 1; }
"$py" - "$out/complete/ex05_pd_design/summary.json" "$failed" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "suspect", s["status"]
reasons = " ".join(s["suspect_reasons"])
assert sys.argv[2] in reasons and "status is failed" in reasons and "end of input" in reasons, reasons
print("named failed input: suspect:", reasons)
PY
echo "upstream unfinished: ok"
