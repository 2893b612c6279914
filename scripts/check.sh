#!/usr/bin/env bash
# One command from a fresh Debian machine to a tested toolkit: installs what is
# missing, builds, and runs the whole test suite (ctest). CI runs exactly this, then
# the same again with --sanitize (.ci/run).
#
#   scripts/check.sh              build/ (or $DOFBOX_BUILD_DIR), plain build
#   scripts/check.sh --sanitize   build-sanitize/ (or $DOFBOX_SANITIZE_BUILD_DIR), every
#                                 project target built with -fsanitize=address,undefined
#                                 (AddressSanitizer, LeakSanitizer, UBSan); the whole
#                                 suite runs with every report fatal
#
# DOFBOX_JOBS sets the build and ctest parallelism (default: nproc).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${DOFBOX_JOBS:-$(nproc)}"

sanitize=0
case "$#:${1:-}" in
  0:) ;;
  1:--sanitize) sanitize=1 ;;
  1:-h|1:--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "check.sh: unknown argument '$*' (usage: scripts/check.sh [--sanitize])" >&2; exit 2 ;;
esac

now() { date +%s; }
t_start=$(now)
# The phases' wall times, printed at the end whatever the outcome.
phases() {
  local t_end; t_end=$(now)
  echo "check.sh$([ "$sanitize" -eq 1 ] && echo " --sanitize") phases: packages $((t_packages - t_start)) s," \
       "build $((t_build - t_packages)) s, tests $((t_end - t_build)) s, total $((t_end - t_start)) s" \
       "($(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg))"
}
"$root/scripts/install-deps.sh" --for tests
t_packages=$(now)

if [ "$sanitize" -eq 0 ]; then
  build="${DOFBOX_BUILD_DIR:-$root/build}"
  "$root/scripts/build.sh" --for tests
  t_build=$(now)
  status=0
  ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 600 || status=$?
  phases
  exit "$status"
fi

# --- sanitized build and run ---------------------------------------------------------
build="${DOFBOX_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
# The cache keeps DOFBOX_SANITIZE when build.sh configures again. Benchmarks are not
# part of ctest, so the sanitized build leaves them out.
generator=()  # Ninja for a new folder, as build.sh does
if [ ! -e "$build/CMakeCache.txt" ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
# -Og -g1, not RelWithDebInfo's -O2 -g: instrumented code generation is the sanitized
# run's main cost, and -Og compiles the test sources 3x faster than -O2 -g with the
# sanitizers (53 s against 161 s for ten of them) while keeping every check; line tables
# (-g1) are all a sanitizer's stack trace needs.
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-Og -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-Og -g1 -DNDEBUG" \
  -DDOFBOX_SANITIZE=address,undefined -DDOFBOX_BUILD_BENCH=OFF >/dev/null
DOFBOX_BUILD_DIR="$build" "$root/scripts/build.sh"
t_build=$(now)

# Every report aborts its process. An ASan or LSan report also goes to a file in $logs,
# and any file there fails the run: a CLI test that expects a program to fail (exit != 0)
# would otherwise pass over a sanitizer abort. (GCC's UBSan, a separate runtime next to
# ASan's, ignores log_path and reports on stderr only.) Only our binaries carry the
# sanitizer runtimes (linked in, no LD_PRELOAD), so Python and Octave started by a test
# run uninstrumented and ignore these variables.
logs="$build/sanitizer-logs"
rm -rf "$logs"
mkdir -p "$logs"
supp="$root/tests/sanitizers"
unset LD_PRELOAD
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1:check_initialization_order=1:strict_init_order=1:log_path=$logs/asan"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp"

status=0
# Sanitized binaries run 2-3x slower: a longer per-test limit than the plain run.
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 1200 || status=$?

reports=("$logs"/*)
if [ -e "${reports[0]}" ]; then
  echo
  echo "check.sh --sanitize: ${#reports[@]} sanitizer report(s) in $logs:"
  for r in "${reports[@]}"; do
    echo "---- $r"
    cat "$r"
  done
  [ "$status" -ne 0 ] || status=1
fi
if [ "$status" -eq 0 ]; then
  echo "check.sh --sanitize: all tests passed under AddressSanitizer, LeakSanitizer and UBSan, no report"
fi
phases
exit "$status"
