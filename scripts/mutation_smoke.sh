#!/usr/bin/env bash
# Mutation smoke run: each planted regression of tests/mutation/mutants.toml, applied to
# a scratch copy of the tree, must make the tests it names fail (scripts/mutation_smoke.py
# --help). Not part of ctest: it rebuilds once per mutant (bench/README.md gives its time).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
exec python3 "$here/mutation_smoke.py" "$@"
