#!/usr/bin/env bash
# Regenerates the result folders of the simulated bench: every exercise program in
# build/bin (ex01 ... ex11, in order, so ex05 finds ex01's efficiency and ex06 ex05's
# gains), then every plot script. For a teaching assistant: --kits N makes N kits
# (one seed each, e.g. one per student group) under OUT/kit-01 ... OUT/kit-NN.
#
#   scripts/regenerate.sh [--bin DIR] [--out DIR] [--kits N] [--seed S] [--quick]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="$root/build/bin"
out="$root/results"
kits=1
seed=1
quick=()
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --kits) kits="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --quick) quick=(--quick); shift ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "regenerate.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$kits" =~ ^[0-9]+$ ]] && [ "$kits" -ge 1 ] || { echo "regenerate.sh: --kits '$kits' must be a positive integer" >&2; exit 2; }
[[ "$seed" =~ ^[0-9]+$ ]] || { echo "regenerate.sh: --seed '$seed' must be a non-negative integer" >&2; exit 2; }
shopt -s nullglob
exercises=("$bin"/ex[0-9][0-9]_*)
[ ${#exercises[@]} -gt 0 ] || { echo "regenerate.sh: no exercise programs in $bin: build first (scripts/build.sh)" >&2; exit 1; }
python="$("$root/scripts/python_with_matplotlib.sh")"

failed=()
plot_pids=()
plot_names=()
start=$(date +%s.%N)
for ((k = 1; k <= kits; k++)); do
  kit_seed=$((seed + 100 * (k - 1)))
  if [ "$kits" -eq 1 ]; then kit_out="$out"; else kit_out="$(printf '%s/kit-%02d' "$out" "$k")"; fi
  mkdir -p "$kit_out/logs"
  echo "== kit $k of $kits: seed $kit_seed -> $kit_out"
  for exe in "${exercises[@]}"; do
    name="$(basename "$exe")"
    log="$kit_out/logs/$name.log"
    t0=$(date +%s.%N)
    if "$exe" --yes --seed "$kit_seed" --out "$kit_out" "${quick[@]}" > "$log" 2>&1 </dev/null; then
      status=ok
    else
      status="FAILED (see $log)"; failed+=("kit $k $name")
    fi
    printf '  %-28s %6.1f s  %s\n' "$name" "$(echo "$(date +%s.%N) - $t0" | bc)" "$status"
    number="${name:2:2}"
    plot="$root/scripts/plot_ex$number.py"
    if [ "$status" = ok ] && [ -f "$plot" ]; then
      # Plots run beside the next exercise: matplotlib's start-up is most of their cost.
      "$python" "$plot" "$kit_out/$name" > "$kit_out/logs/plot_ex$number.log" 2>&1 &
      plot_pids+=("$!"); plot_names+=("kit $k plot_ex$number.py ($kit_out/logs/plot_ex$number.log)")
    fi
  done
done
for i in "${!plot_pids[@]}"; do
  wait "${plot_pids[$i]}" || failed+=("${plot_names[$i]}")
done
printf 'regenerated %d kit(s) in %.1f s\n' "$kits" "$(echo "$(date +%s.%N) - $start" | bc)"
if [ ${#failed[@]} -gt 0 ]; then
  printf 'failed: %s\n' "${failed[@]}" >&2
  exit 1
fi
