# Checks a CLI test cannot run here are reported to ctest as skipped, never as passed.
# source it, call skip_check for each check left out, and end with finish_checks:
# the test then exits 77 (ctest's SKIP_RETURN_CODE, tests/CMakeLists.txt) after every
# other check passed. Under CI=true a check of something scripts/install-deps.sh
# provides may not be left out: skip_check fails the test there instead.
skipped_checks=()

skip_check() {  # skip_check WHAT WHY
  if [ "${CI:-}" = "true" ]; then
    echo "FAIL: $1 not checked: $2; under CI=true scripts/install-deps.sh provides it" >&2
    exit 1
  fi
  echo "SKIPPED: $1: $2"
  skipped_checks+=("$1")
}

finish_checks() {  # exit 77 if any check was skipped, else return
  if [ ${#skipped_checks[@]} -gt 0 ]; then
    echo "skipped ${#skipped_checks[@]} check(s): ${skipped_checks[*]}"
    exit 77
  fi
}
