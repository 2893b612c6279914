#!/usr/bin/env bash
# Configures and builds the toolkit into build/ (executables in build/bin/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DOFBOX_BUILD_DIR:-$root/build}"
jobs="${DOFBOX_JOBS:-$(nproc)}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$jobs"
