#!/usr/bin/env bash
# The hand-in (docs/handing-in.md), end to end on real runs: ex07 and the toolkit's ex09
# on the simulated robot, then the student's program (build/bin/student_gait, the
# exercise-9 template) writing its own result folder with its video through
# GaitRunRecord. report.sh writes answers.md once and never overwrites it; --photo and
# --video copy the student's media; --hand-in refuses while points are unanswered
# (exit 1, naming them), then writes report.pdf and code.zip. Headless Chromium sees the
# answer, the photo, the film and the student's run (with its video) in the report; the
# zip holds the program's sources and build file, the robot and gait files, answers.md
# and a MANIFEST.txt with the sizes, and no build output, result or video; pdftotext
# finds an answer and the program's name in the PDF.
set -euo pipefail
BIN=$1
SRC=$2
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
python="$("$SRC/scripts/python_with_matplotlib.sh")"
R="$SRC/scripts/report.sh"
K="$OUT/results"
fail() { echo "hand_in: $*" >&2; exit 1; }

"$BIN/ex07_robot_design" --quick --yes --out "$K" > "$OUT/ex07.txt"
"$BIN/ex09_gait_control" --quick --yes --no-video --out "$K" --run forward:1 > "$OUT/ex09.txt"
# The student's program, with its video (the graded demonstration).
"$BIN/student_gait" --plan forward:0.5,stop:0.2,backward:0.5 --out "$K" > "$OUT/student.txt"
own="$K/ex09_gait_control/programs/student_gait"
for f in data.csv summary.json video.mp4 figures/frames.png; do
  [ -s "$own/$f" ] || { cat "$OUT/student.txt" >&2; fail "the student's run wrote no $f"; }
done
"$python" - "$own/summary.json" "$SRC" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["exercise"] == "ex09_gait_control", s["exercise"]
assert s["provenance"]["program"] == "student_gait", s["provenance"]
assert s["provenance"]["command_line"][0].endswith("student_gait"), s["provenance"]["command_line"]
assert s["parameters"]["robot"].endswith("robots/inchworm.toml"), s["parameters"]
assert s["parameters"]["gait_file"].endswith("gaits/inchworm_wave.toml"), s["parameters"]
assert s["parameters"]["video"] == "video.mp4", s["parameters"]["video"]
assert s["results"]["bus_cycles"]["value"] > 100, s["results"]
assert s["status"] == "ok", s
PY
# The toolkit's own ex09 run is still there, beside the student's.
[ -f "$K/ex09_gait_control/summary.json" ] || fail "the student's run removed the toolkit's ex09 run"

# First report: answers.md written, every point unanswered; the hand-in refuses.
"$R" "$K" > "$OUT/r1.txt"
grep -q "answers: $K/answers.md (written now" "$OUT/r1.txt" || { cat "$OUT/r1.txt" >&2; fail "answers.md not announced"; }
grep -q "^## 9.1 Code a short program" "$K/answers.md" || fail "answers.md lacks exercise 9's point"
grep -q "^# Exercise 11 (bonus): Movements of a mass" "$K/answers.md" || fail "answers.md lacks exercise 11"
set +e
"$R" --hand-in "$K" > "$OUT/h1.txt" 2> "$OUT/h1.err"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "--hand-in with no answers: exit $rc, expected 1"
grep -q "31 point(s) unanswered in $K/answers.md: 1.1, 1.2, " "$OUT/h1.err" || { cat "$OUT/h1.err" >&2; fail "refusal does not name the points"; }
[ ! -e "$K/hand-in/code.zip" ] || fail "--hand-in refused but wrote code.zip"

# The student answers every point (one answer too long) and adds a photo and a film.
"$python" - "$K/answers.md" <<'PY'
import re, sys
path = sys.argv[1]
text = open(path).read()
def answer(m):
    key = m.group(1)
    if key == "9.1":
        body = "The inchworm walks with a **travelling wave**: student_gait streams it over the bus."
    elif key == "1.1":
        body = "\n".join(f"Line {i} of an answer that is longer than its limit." for i in range(6))
    else:
        body = f"Answer to point {key}."
    return m.group(0) + "\n" + body + "\n"
open(path, "w").write(re.sub(r"^## (\d+\.\d+) .*$", answer, text, flags=re.M))
PY
before=$(sha1sum "$K/answers.md")
ffmpeg -nostdin -loglevel error -f lavfi -i testsrc=duration=1:size=320x240:rate=10 -pix_fmt yuv420p "$OUT/demo.mp4"
cp "$K/ex07_robot_design/figures/photo_side.png" "$OUT/my_robot.png"
"$R" --photo "$OUT/my_robot.png" --video "$OUT/demo.mp4" "$K" > "$OUT/r2.txt"
[ "$(sha1sum "$K/answers.md")" = "$before" ] || fail "report.sh overwrote answers.md"
grep -q "31 of 31 answered, 1 over their limit" "$OUT/r2.txt" || { cat "$OUT/r2.txt" >&2; fail "answer counts"; }
[ -f "$K/ex07_robot_design/photos/my_robot.png" ] && [ -f "$K/ex09_gait_control/videos/demo.mp4" ] || fail "media not copied"
# A bad --photo is a usage error.
if "$R" --photo "$OUT/demo.mp4" "$K" 2> "$OUT/p.err"; then fail "--photo took a video"; else test $? -eq 2; fi

page="$K/report/index.html"
"$python" "$SRC/tests/report/browser_check.py" "$page" --sections ex07,ex09 \
  --shown "point-9.1:streams it over the bus" --shown "answers-state:31 of 31 points answered" \
  --shown "answers-state:1 over their line limit" --shown "point-1.1:Over the limit" \
  --shown "ex09:Shown: the run of your program student_gait" \
  --image "point-7.2:photos/my_robot.png" --video "point-9.1:videos/demo.mp4" \
  --video "point-9.1:programs/student_gait/video.mp4" --image "point-9.1:programs/student_gait/figures/frames.png"

# The hand-in: the PDF and the zip (with an upload limit they exceed, for its warning).
"$R" --hand-in --upload-limit-mb 0.001 "$K" > "$OUT/h2.txt" 2> "$OUT/h2.err" ||
  { cat "$OUT/h2.txt" "$OUT/h2.err" >&2; fail "--hand-in failed"; }
grep -q "warning: answers over their line limit: 1.1" "$OUT/h2.err" || { cat "$OUT/h2.err" >&2; fail "no over-limit warning"; }
grep -q "warning: report.pdf is .* MB, above the 0.001 MB assumed" "$OUT/h2.err" || { cat "$OUT/h2.err" >&2; fail "no size warning"; }
pdf="$K/hand-in/report.pdf"
zip="$K/hand-in/code.zip"
head -c 5 "$pdf" | grep -q "%PDF-" || fail "$pdf is not a PDF"
pdftotext "$pdf" "$OUT/report.txt"
grep -q "travelling wave: student_gait streams it over the bus" "$OUT/report.txt" || fail "the answer is not in the PDF"
grep -q "Shown: the run of your program student_gait" "$OUT/report.txt" || fail "the student's program is not named in the PDF"
grep -q "demo.mp4" "$OUT/report.txt" || fail "the film's name is not in the PDF"
mkdir "$OUT/unzipped"
unzip -q "$zip" -d "$OUT/unzipped"
(cd "$OUT/unzipped" && find . -type f | sed 's|^\./||' | sort) > "$OUT/zip.txt"
for f in code/student_gait/main.cpp code/student_gait/CMakeLists.txt code/student_gait/keyboard.cpp \
         robot/inchworm.toml robot/gaits/inchworm_wave.toml answers.md MANIFEST.txt; do
  grep -qx "$f" "$OUT/zip.txt" || { cat "$OUT/zip.txt" >&2; fail "code.zip lacks $f"; }
done
if grep -E '\.(mp4|csv|mat|json|o|a|png)$|CMakeCache|(^|/)build|results/' "$OUT/zip.txt"; then fail "code.zip holds outputs"; fi
cmp -s "$OUT/unzipped/answers.md" "$K/answers.md" || fail "the zip's answers.md differs"
# MANIFEST.txt: every other file of the zip with its true size.
"$python" - "$OUT/unzipped" <<'PY'
import os, sys
root = sys.argv[1]
listed = {}
for line in open(os.path.join(root, "MANIFEST.txt")):
    if line.strip() and not line.startswith("#"):
        size, name = line.split(None, 1)
        listed[name.strip()] = int(size)
files = {os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs} - {"MANIFEST.txt"}
assert set(listed) == files, (sorted(set(listed) ^ files))
for name, size in listed.items():
    assert os.path.getsize(os.path.join(root, name)) == size, name
PY
echo "hand_in: ok ($(wc -l < "$OUT/zip.txt") files in code.zip, PDF $(stat -c %s "$pdf") bytes)"
