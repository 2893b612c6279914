#!/usr/bin/env bash
# Prints the path of a Python interpreter that imports matplotlib, numpy and scipy
# (the plot scripts need all three). Tries $DOFBOX_PYTHON, then Debian's
# /usr/bin/python3, then python3 and python on PATH (which may be a pyenv or venv
# interpreter without them). Exits 1 with the missing packages named otherwise.
#
#   python="$(scripts/python_with_matplotlib.sh)" && "$python" scripts/plot_example.py
set -u

candidates=()
if [ -n "${DOFBOX_PYTHON:-}" ]; then candidates+=("$DOFBOX_PYTHON"); fi
candidates+=(/usr/bin/python3)
for name in python3 python; do
  if found="$(command -v "$name" 2>/dev/null)"; then candidates+=("$found"); fi
done

check='
import importlib.util, sys
missing = [m for m in ("matplotlib", "numpy", "scipy") if importlib.util.find_spec(m) is None]
print(" ".join(missing))
sys.exit(1 if missing else 0)
'

report=()
seen=" "
for python in "${candidates[@]}"; do
  case "$seen" in *" $python "*) continue ;; esac
  seen="$seen$python "
  if [ ! -x "$python" ]; then
    report+=("  $python: not found")
    continue
  fi
  if missing="$("$python" -c "$check" 2>/dev/null)"; then
    # Resolve pyenv shims and the like to the real interpreter.
    "$python" -c 'import sys; print(sys.executable)'
    exit 0
  fi
  report+=("  $python: missing ${missing:-python modules (the interpreter does not run)}")
done

{
  echo "python_with_matplotlib: no Python interpreter imports matplotlib, numpy and scipy:"
  printf '%s\n' "${report[@]}"
  echo "Install them for Debian's python3 with:"
  echo "  sudo apt-get install python3-matplotlib python3-scipy python3-numpy"
  echo "(or run scripts/install-deps.sh; PyPI is not needed), or set DOFBOX_PYTHON."
} >&2
exit 1
