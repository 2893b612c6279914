#!/usr/bin/env bash
# scripts/report.sh on a real regenerated kit (every value a discussion point names is
# one its exercise writes: tests/report/check_named_values.py), opened in headless
# Chromium: every linked figure, photo and video resolves, nothing is requested off the machine, each exercise
# has its section, a constructed suspect result is marked (without relying on colour), a
# bench run newer than the simulated one is the one shown, the screenshot is not blank,
# and --pdf prints one A4 page or more per exercise. The class overview of two kits: the
# same checks, the suspect cell marked and linked to the kit's report. Usage errors exit 2.
set -euo pipefail
BIN=$1
SRC=$2
source "$SRC/tests/cli/skips.bash"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
python="$("$SRC/scripts/python_with_matplotlib.sh")"
R="$SRC/scripts/report.sh"

# Usage errors: exit 2 and one line.
for args in "--bogus" "$OUT/none" "--class $OUT/none" "--from elsewhere $OUT"; do
  set +e
  # shellcheck disable=SC2086
  "$R" $args > "$OUT/u.out" 2> "$OUT/u.err"
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "report.sh $args: exit $rc, expected 2" >&2; cat "$OUT/u.err" >&2; exit 1; }
  [ "$(wc -l < "$OUT/u.err")" -eq 1 ] || { echo "report.sh $args: not one line" >&2; cat "$OUT/u.err" >&2; exit 1; }
done

# The checker itself trips on a page that would fetch from the network.
mkdir -p "$OUT/net"
printf '<!DOCTYPE html><html><body><section id="a"><div style="height:40px;background:url(https://example.com/x.png)">x</div></section></body></html>' > "$OUT/net/index.html"
if "$python" "$SRC/tests/report/browser_check.py" "$OUT/net/index.html" 2> "$OUT/net.err"; then
  echo "browser_check passed a page that links https://example.com" >&2; exit 1
fi
grep -q "example.com" "$OUT/net.err" || { cat "$OUT/net.err" >&2; exit 1; }

# One real kit, every exercise with its figures.
K="$OUT/class/kit-01"
"$SRC/scripts/regenerate.sh" --bin "$BIN" --out "$K" --quick --jobs 2 > "$OUT/regen.txt"
# Every value a discussion point names is one its exercise's summary.json writes.
"$python" "$SRC/tests/report/check_named_values.py" "$K"
# regenerate.sh leaves the robot videos out (their cost); one short ex09 run with its video,
# so that the report links a video and its contact sheet.
"$BIN/ex09_gait_control" --quick --yes --out "$K" --run forward:1 > "$OUT/ex09.txt"
[ -f "$K/ex09_gait_control/video.mp4" ] || skip_check "ex09's video in the report" "ex09 wrote no video (no EGL here?)"

# A constructed suspect result (ex03) and a bench run of ex02 newer than its simulated run.
"$python" - "$K" <<'PY'
import json, shutil, sys
from pathlib import Path
k = Path(sys.argv[1])
p = k / "ex03_resolution" / "summary.json"
j = json.loads(p.read_text())
j["status"] = "suspect"
j["suspect_reasons"] = ["constructed: pot_sd_rad = 3 rad, outside [0, 0.1] rad"]
p.write_text(json.dumps(j))
bench = k / "ex02_backlash" / "runs" / "20991231T000000Z"
shutil.copytree(k / "ex02_backlash", bench, ignore=shutil.ignore_patterns("runs"))
p = bench / "summary.json"
j = json.loads(p.read_text())
j["provenance"]["bench"] = "/dev/ttyUSB0"
j["provenance"]["date"] = "2099-12-31T00:00:00Z"
j["provenance"]["seed"] = None
p.write_text(json.dumps(j))
PY

"$R" --pdf "$K" > "$OUT/report.txt"
grep -q "report: $K/report/index.html" "$OUT/report.txt" || { cat "$OUT/report.txt" >&2; exit 1; }
page="$K/report/index.html"
sections=ex01,ex02,ex03,ex04,ex05,ex06,ex07,ex08,ex09,ex10,ex11
"$python" "$SRC/tests/report/browser_check.py" "$page" --sections "$sections" --suspect ex03
grep -q "runs/20991231T000000Z/figures/backlash_vs_position.png" "$page" ||
  { echo "report: the newer bench run of ex02 is not the one shown" >&2; exit 1; }
grep -q "bench, port /dev/ttyUSB0" "$page" || { echo "report: ex02's bench provenance not shown" >&2; exit 1; }
if [ -f "$K/ex09_gait_control/video.mp4" ]; then
  grep -q '<video controls preload="metadata" src="../ex09_gait_control/video.mp4"' "$page" ||
    { echo "report: ex09's video is not in the report" >&2; exit 1; }
fi
grep -q "Your answer" "$page" || { echo "report: no placeholder for the student's answers" >&2; exit 1; }
# The PDF: a real PDF, one page or more per exercise (each section starts a page).
pdf="$K/report/report.pdf"
head -c 5 "$pdf" | grep -q "%PDF-" || { echo "report: $pdf is not a PDF" >&2; exit 1; }
pages=$("$python" -c 'import re, sys; print(len(re.findall(rb"/Type\s*/Page(?!s)", open(sys.argv[1], "rb").read())))' "$pdf")
[ "$pages" -ge 12 ] || { echo "report: $pdf has $pages pages, expected at least 12 (cover + 11 exercises)" >&2; exit 1; }

# The class overview: kit-02 is kit-01 with a suspect ex10.
cp -r "$K" "$OUT/class/kit-02"
rm -rf "$OUT/class/kit-02/report"
"$python" - "$OUT/class/kit-02" <<'PY'
import json, sys
from pathlib import Path
p = Path(sys.argv[1]) / "ex10_robot_speed" / "summary.json"
j = json.loads(p.read_text())
j["status"] = "suspect"
j["suspect_reasons"] = ["constructed: forward_speed = -0.8 mm/s, the robot did not advance"]
p.write_text(json.dumps(j))
PY
"$R" --class "$OUT/class" > "$OUT/class.txt"
grep -q "class overview: $OUT/class/index.html (2 kits)" "$OUT/class.txt" || { cat "$OUT/class.txt" >&2; exit 1; }
"$python" "$SRC/tests/report/browser_check.py" "$OUT/class/index.html" --suspect "kit-02:forward_speed"
[ -f "$OUT/class/kit-02/report/index.html" ] || { echo "class overview: kit-02's own report not written" >&2; exit 1; }
grep -q 'href="kit-02/report/index.html#ex10"' "$OUT/class/index.html" ||
  { echo "class overview: the suspect cell does not link to kit-02's report" >&2; exit 1; }
finish_checks
echo "report_in_browser: ok ($pages PDF pages)"
