#!/usr/bin/env bash
# Installs every Debian package the DOF BOX II toolkit needs. Idempotent: packages
# already present are skipped, and apt is only consulted when something is missing.
set -euo pipefail
case "$#:${1:-}" in
  0:) ;;
  1:-h|1:--help) sed -n '2,3p' "$0" | sed 's/^# //'; exit 0 ;;
  *) echo "install-deps.sh: unexpected argument '$*' (usage: scripts/install-deps.sh)" >&2; exit 2 ;;
esac

packages=(
  # build
  build-essential cmake ninja-build pkg-config git
  # C++ libraries
  libeigen3-dev libboost-dev libboost-system-dev libfmt-dev libcli11-dev
  libmatio-dev libtomlplusplus-dev nlohmann-json3-dev
  libmujoco-dev libqhull-dev
  # pictures and videos of the simulated robot (issue 11): MuJoCo's renderer on Mesa's
  # headless EGL (llvmpipe), PNG files, H.264 by ffmpeg (ffprobe checks it in the tests)
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libpng-dev ffmpeg
  # the live view (dofbox-view, --view): a GLFW window; its CI test runs it under Xvfb
  # and plays mouse and keys at it with xdotool
  libglfw3-dev xvfb xauth xdotool
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # fuzzing (libFuzzer + sanitizers come with clang's runtime)
  clang libclang-rt-14-dev
  # plots and independent checks
  python3 python3-numpy python3-scipy python3-matplotlib
  octave octave-control gnuplot-nox fonts-freefont-otf
  # the lab report and class overview (scripts/report.sh): templates, PDF, browser tests
  python3-jinja2 chromium
  # terminal tests
  socat bc
  # spreading a class's regeneration over machines (README, "For teaching assistants")
  parallel
)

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
  echo "install-deps: all ${#packages[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The dashboard's live plots (dofbox dashboard): uPlot, a small plotting library made for
# time series, from the npm registry (Debian does not package it), pinned, into a
# git-ignored folder of the data that the dashboard serves itself: the page needs no
# network. npm comes with Node.js; Debian's npm package is only installed when neither is.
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
