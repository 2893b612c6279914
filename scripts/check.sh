#!/usr/bin/env bash
# One command from a fresh Debian machine to a tested toolkit: installs what is
# missing, builds, and runs the whole test suite (ctest). CI runs exactly this.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DOFBOX_BUILD_DIR:-$root/build}"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
ctest --test-dir "$build" --output-on-failure -j "${DOFBOX_JOBS:-$(nproc)}" --timeout 600
