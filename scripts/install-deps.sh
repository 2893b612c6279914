#!/usr/bin/env bash
# Installs the Debian packages the DOF BOX II toolkit needs for a purpose. Idempotent:
# packages already present are skipped, and apt is only consulted when something is missing.
#
#   scripts/install-deps.sh [--for lab|tests|all]   (default: all)
#
#   lab    what scripts/lab.sh uses: build the exercises and tools, run them, draw the
#          figures, write the report and its PDF
#   tests  lab plus what scripts/check.sh adds: GoogleTest, Google Benchmark, the
#          independent checks (Octave), the live view's X server, terminal tools, fuzzing
#   all    the same as tests today (every package any script of the project uses)
#   --list print the packages of the purpose, one a line, and install nothing
set -euo pipefail
usage="usage: scripts/install-deps.sh [--for lab|tests|all] [--list]"
purpose=all
list_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --for)
      [ $# -ge 2 ] || { echo "install-deps.sh: --for needs a purpose: lab, tests or all ($usage)" >&2; exit 2; }
      case "$2" in
        lab|tests|all) purpose="$2" ;;
        *) echo "install-deps.sh: unknown purpose '$2' (lab, tests or all; $usage)" >&2; exit 2 ;;
      esac
      shift 2 ;;
    --list) list_only=1; shift ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "install-deps.sh: unexpected argument '$1' ($usage)" >&2; exit 2 ;;
  esac
done

# The one list of what each purpose needs.
lab_packages=(
  # build
  build-essential cmake ninja-build pkg-config git
  # C++ libraries
  libeigen3-dev libboost-dev libboost-system-dev libfmt-dev libcli11-dev
  libmatio-dev libtomlplusplus-dev nlohmann-json3-dev
  libmujoco-dev libqhull-dev
  # pictures and videos of the simulated robot: MuJoCo's renderer on Mesa's headless
  # EGL (llvmpipe), PNG files, H.264 by ffmpeg
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libpng-dev ffmpeg
  # the live view (dofbox-view, --view) is a GLFW window, linked by the library
  libglfw3-dev
  # figures
  python3 python3-numpy python3-scipy python3-matplotlib
  # the lab report (scripts/report.sh): templates, the student's answers.md rendered as
  # Markdown, and its PDF printed by Chromium; lab.sh --time
  python3-jinja2 python3-markdown chromium bc
)
test_packages=(
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # fuzzing (libFuzzer + sanitizers come with clang's runtime)
  clang libclang-rt-14-dev
  # independent checks of the figures and results in Octave (headless: gnuplot)
  octave octave-control gnuplot-nox fonts-freefont-otf
  # the live view's test runs it under Xvfb and plays mouse and keys at it
  xvfb xauth xdotool
  # the hand-in test reads the PDF's text (pdftotext) and unpacks the code zip
  poppler-utils unzip
  # terminal tests
  socat
  # spreading a class's regeneration over machines (README, "For teaching assistants"),
  # tested by tests/cli/regenerate_parallel.sh
  parallel
)
case "$purpose" in
  lab) packages=("${lab_packages[@]}") ;;
  tests|all) packages=("${lab_packages[@]}" "${test_packages[@]}") ;;
esac

if [ "$list_only" -eq 1 ]; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi

# One dpkg-query for all of them (one call per package cost ~1 s of every lab.sh run).
# It exits 1 when dpkg has never heard of one of them (a package new to this machine):
# expected, not an error; under pipefail it would end this script silently.
installed=" $( (dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null || true) |
  awk '$NF == "installed" && $(NF-1) == "ok" {sub(/:.*/, "", $1); printf "%s ", $1}')"
missing=()
for p in "${packages[@]}"; do
  case "$installed" in *" $p "*) ;; *) missing+=("$p") ;; esac
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages for '$purpose' present"
else
  echo "install-deps: installing for '$purpose': ${missing[*]}"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The dashboard's live plots (dofbox dashboard, a bench tool: every purpose): uPlot, a
# small plotting library made for time series, from the npm registry (Debian does not
# package it), pinned, into a git-ignored folder of the data that the dashboard serves
# itself: the page needs no network. npm comes with Node.js; Debian's npm package is only
# installed when neither is.
uplot_version=1.6.32
vendor="$(cd "$(dirname "$0")/.." && pwd)/data/dashboard/vendor"
if ! grep -qs "\"version\": \"$uplot_version\"" "$vendor/node_modules/uplot/package.json"; then
  if ! command -v npm > /dev/null; then
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq --no-install-recommends npm
  fi
  echo "install-deps: uPlot $uplot_version (npm registry) into $vendor"
  npm install --prefix "$vendor" --no-audit --no-fund --loglevel=error "uplot@$uplot_version"
fi
