# Shared by bench_faults_ex10.sh and bench_faults_ex11.sh (sourced): dofbox-sim --robot,
# and a gait of the inchworm short enough (0.4 s, +/-4 deg) that the walks between the
# prompts take a fraction of a second: the subject is the prompts, not the walk.
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
start_sim --robot "$SRC/data/robots/inchworm.toml"
py="$("$SRC/scripts/python_with_matplotlib.sh")"
gait="$tmp/short_wave.toml"
{
  printf '[gait]\nname = "short_wave"\nrobot = "inchworm"\nperiod_s = 0.4\ninterpolation = "linear"\n'
  for phase in 0.0 0.5; do
    sign=$([ "$phase" = 0.0 ] && echo "" || echo "-")
    printf '\n[[keyframe]]\nphase = %s\n[keyframe.angles_deg]\n' "$phase"
    for m in m1 m2 m3 m4 m5 m6; do printf '%s = %s4.0\n' "$m" "$sign"; done
  done
} > "$gait"
# --timeout-ms 2000: dofbox-sim --robot computes the physics before it answers (bench_video.sh).
robot_args=(--port "$tmp/bench" --timeout-ms 2000 --gait "$gait" --no-video --quick)
