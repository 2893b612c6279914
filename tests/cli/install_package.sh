#!/usr/bin/env bash
# The installable package (docs/writing-your-own-program.md): `cmake --install` into a
# temporary prefix; examples/student_gait configured with find_package(dofbox) against
# that prefix only, built, and run on the simulated robot (it walks forwards, then
# back, and writes ex09's result folder with its video); an installed exercise run
# with no data directory in the environment finds the prefix's share/dofbox and writes
# ./results.
set -euo pipefail
BIN=$1
SRC=$2
BUILD=$(dirname "$BIN")
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
P=$TMP/prefix
unset DOFBOX_DATA_DIR DOFBOX_RESULTS_DIR

if ! cmake --install "$BUILD" --prefix "$P" > "$TMP/install.txt" 2>&1; then
  cat "$TMP/install.txt"
  echo "FAIL: cmake --install (every exercise and tool must be built first: cmake --build $BUILD)"; exit 1
fi
test -f "$P/lib/cmake/dofbox/dofboxConfig.cmake"
test -f "$P/lib/cmake/dofbox/dofboxConfigVersion.cmake"
test -f "$P/lib/libdofbox_base.a"
test -f "$P/include/dofbox/base/version.hpp"
test -f "$P/include/dofbox/lab/bench_connection.hpp"
test -f "$P/share/dofbox/module.toml"
test -f "$P/share/dofbox/robots/inchworm.toml"
test -x "$P/bin/ex09_gait_control"
test -x "$P/bin/dofbox-sim"
if ls "$P/bin" | grep -q -E '^(dofbox_tests|bench_)'; then echo "tests/benchmarks installed"; exit 1; fi

# The example against the prefix, with the main build's compiler (and sanitizers, if
# the libraries were built with them).
cache_value() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt"; }
CONFIG=(-DCMAKE_PREFIX_PATH="$P" -DCMAKE_CXX_COMPILER="$(cache_value CMAKE_CXX_COMPILER)")
CONFIG+=(-DCMAKE_BUILD_TYPE="$(cache_value CMAKE_BUILD_TYPE)")
CONFIG+=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(cache_value CMAKE_CXX_FLAGS_RELWITHDEBINFO)")
if SAN=$(cache_value DOFBOX_SANITIZE) && [ -n "$SAN" ]; then CONFIG+=(-DCMAKE_CXX_FLAGS="-fsanitize=$SAN"); fi
cmake -S "$SRC/examples/student_gait" -B "$TMP/build" "${CONFIG[@]}" > "$TMP/configure.txt"
cmake --build "$TMP/build" -j2 > "$TMP/build.txt" || { cat "$TMP/build.txt"; exit 1; }

mkdir "$TMP/work" && cd "$TMP/work"
"$TMP/build/student_gait" --plan forward:2,stop:0.5,backward:2 --no-video > "$TMP/walk.txt"
cat "$TMP/walk.txt"
# Its data came from the prefix, not from the source tree it was built next to.
grep -q "robot inchworm (6 joints, $P/share/dofbox/robots/inchworm.toml)" "$TMP/walk.txt"
grep -q "bench simulated" "$TMP/walk.txt"
python3 - "$TMP/walk.txt" <<'PY'
import re, sys
x = {m.group(1): float(m.group(2)) for m in
     re.finditer(r"^(forward|backward) [0-9.]+ s: .* centre of mass x ([-+0-9.]+) mm$", open(sys.argv[1]).read(), re.M)}
assert x["forward"] > 10.0, x            # two periods forwards (~10 mm each, issue 10's straight wave): to +x
assert x["backward"] < x["forward"] - 20.0, x   # two periods back: it came back
PY
grep -q "^done; centre of mass travelled" "$TMP/walk.txt"
# DOFBOX_DATA_DIR still overrides the package's data.
cp -r "$P/share/dofbox" "$TMP/mydata"
DOFBOX_DATA_DIR=$TMP/mydata "$TMP/build/student_gait" --plan stop:0.1 > "$TMP/override.txt"
grep -q "$TMP/mydata/robots/inchworm.toml" "$TMP/override.txt"
# Each run wrote ex09's record through the installed library (dofbox/lab/gait_run_record.hpp)
# into ./results: the last one (simulated, so it replaced the walk's) with its video.
own="$TMP/work/results/ex09_gait_control/programs/student_gait"
test -s "$own/data.csv" && test -s "$own/video.mp4" && test -s "$own/figures/frames.png"
python3 - "$own/summary.json" "$TMP/build/student_gait" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["provenance"]["program"] == "student_gait", s["provenance"]
assert s["parameters"]["executable"] == sys.argv[2], s["parameters"]
assert s["parameters"]["video"] == "video.mp4", s["parameters"]
PY
# A bad plan is a usage error, named.
if "$TMP/build/student_gait" --plan forward:1,sideways:2 2> "$TMP/err.txt"; then exit 1; else test $? -eq 2; fi
grep -q "gait plan item 'sideways:2': unknown 'sideways'" "$TMP/err.txt"

# An installed exercise: the prefix's data, results under ./results of where it runs.
"$P/bin/ex07_robot_design" --quick --yes > "$TMP/ex07.txt"
python3 - "$TMP/work/results/ex07_robot_design/summary.json" "$P" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
text = json.dumps(s)
assert sys.argv[2] + "/share/dofbox/robots/inchworm.toml" in text, "robot file not from the prefix"
assert "joint_count" in text
PY
echo "install package: ok"
