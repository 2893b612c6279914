#!/usr/bin/env bash
# One command from a fresh Debian machine to a full set of results: installs what is
# missing, builds, and runs every exercise of the practical on the simulated bench,
# then renders the figures. Results land in results/ (or $1).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DOFBOX_BUILD_DIR:-$root/build}"
out="${1:-$root/results}"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
"$root/scripts/regenerate.sh" --bin "$build/bin" --out "$out"
