"""Writes the shipped gaits, data/gaits/inchworm_wave.toml and data/gaits/dog_walk.toml,
from their formulas (issue 10: every joint within the module's torque rating less its
margin, data/module.toml). Each file's header comment says what the formula is, why, and
what was measured on it; this script is the one place the keyframes come from.

  PY="$(scripts/python_with_matplotlib.sh)"   # an interpreter with numpy
  "$PY" scripts/make_gaits.py            rewrite both files in data/gaits/
  "$PY" scripts/make_gaits.py --check    exit 1 (naming the file) if a shipped file
                                         differs from what this script writes
  "$PY" scripts/make_gaits.py --out DIR  write into DIR instead
"""
import argparse
import difflib
import functools
import math
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
INCHWORM = ["m1", "m2", "m3", "m4", "m5", "m6"]
DOG = ["spine_front", "spine_rear", "leg_fl", "leg_fr", "leg_rl", "leg_rr"]
DOG_LEG_OFFSETS = {"leg_fl": 0.0, "leg_rr": 0.25, "leg_fr": 0.5, "leg_rl": 0.75}  # lateral sequence
GRID = np.linspace(0.0, 1.0, 20001)  # phase grid of the time warp


def inchworm_bend_deg(u):
    """The inchworm's joint waveform of local phase u: 80 sin(2 pi u) - 8 cos(4 pi u) [deg]
    (+88 deg crest, -72 deg trough)."""
    u = np.asarray(u, dtype=float) % 1.0
    return 80.0 * np.sin(2 * math.pi * u) - 8.0 * np.cos(4 * math.pi * u)


@functools.cache
def inchworm_warp_time():
    """The file's phase at which the shape phase is GRID: the whole robot (every joint alike)
    slowed to 0.2x its pace where x = (3 psi) mod 1 is near 0.75, the shapes at which modules
    land, and the fastest joint's pace evened out halfway elsewhere."""
    x = (GRID * 3.0) % 1.0
    d = (x - 0.75 + 0.5) % 1.0 - 0.5
    rate = np.maximum(1.0 - 0.8 * np.exp(-0.5 * (d / 0.07) ** 2), 0.02)
    fastest = np.zeros_like(GRID)
    for k in range(len(INCHWORM)):
        fastest = np.maximum(fastest, np.abs(np.gradient(inchworm_bend_deg(GRID - k / 3.0), GRID)))
    fastest /= fastest.max()
    rate = rate / np.sqrt(np.maximum(fastest, 0.3))
    time = np.concatenate([[0.0], np.cumsum(0.5 * (1 / rate[1:] + 1 / rate[:-1]) * np.diff(GRID))])
    return time / time[-1]


def inchworm_warp(t):
    """Shape phase psi of the file's phase t (both in [0, 1))."""
    return np.interp(np.asarray(t, dtype=float) % 1.0, inchworm_warp_time(), GRID)


def inchworm_angles_deg(t):
    psi = float(inchworm_warp(t))
    return {m: float(inchworm_bend_deg(psi - k / 3.0)) for k, m in enumerate(INCHWORM)}


def dog_angles_deg(t):
    angles = {"spine_front": 0.0, "spine_rear": 0.0}
    for leg, offset in DOG_LEG_OFFSETS.items():
        angles[leg] = 25.0 + 20.0 * math.sin(2 * math.pi * (t + offset))
    return angles


def peak_joint_speed_rad_s(angles_deg, modules, period_s):
    samples = np.array([[angles_deg(t)[m] for m in modules] for t in GRID[::4]])
    return float(np.max(np.abs(np.diff(np.radians(samples), axis=0))) / (GRID[4] - GRID[0]) / period_s)


def gait_text(header, name, robot, period_s, modules, angles_deg, keyframes):
    lines = [("# " + line).rstrip() for line in header.strip("\n").splitlines()]
    lines += ["", "[gait]", f'name = "{name}"', f'robot = "{robot}"', f"period_s = {period_s:g}",
              'interpolation = "cubic"']
    for i in range(keyframes):
        phase = i / keyframes
        angles = angles_deg(phase)
        lines += ["", "[[keyframe]]", f"phase = {phase:.6f}", "[keyframe.angles_deg]"]
        for m in modules:
            v = angles[m]
            lines.append(f"{m} = {0.0 if abs(v) < 0.005 else v:.2f}")
    return "\n".join(lines) + "\n"


INCHWORM_PERIOD_S = 4.31  # the fastest joint plans 2.8 rad/s (checked below)
DOG_PERIOD_S = 9.0

INCHWORM_HEADER = """\
Travelling-wave gait of the six-module inchworm (data/robots/inchworm.toml), handout 5.5
("move forward and backwards"); exercise 8 asks for such a trajectory in joint space.
Written by scripts/make_gaits.py (do not edit by hand: change the formula there and run
it); format libdofbox/robot/include/dofbox/robot/robot_gait.hpp.

Joint k (k = 0 for m1) follows q_k(t) = f(psi(t / T) - k / 3), T = 4.31 s,
  f(u) = 80 deg sin(2 pi u) - 8 deg cos(4 pi u)       (+88 deg crest, -72 deg trough),
  psi(tau) a time warp of period 1/3 shared by every joint: d psi / d tau proportional to
    (1 - 0.8 exp(-((x - 0.75) / 0.07)^2 / 2)) / sqrt(max(m(psi), 0.3)),  x = (3 psi) mod 1,
    m(psi) = the fastest joint's |df/du| there over its largest value,
sampled at 72 keyframes (periodic cubic). The wave of bends runs from m1 to m6 and the robot
crawls towards +x; played with the phase reversed (GaitDirection::backwards) it walks back.

Torque (issue 10): a module is rated at ~1 N m (handout 3.2.1) and a gait must keep every
shaft torque below 0.85 N m (data/module.toml torque_margin). The peaks of the former wave
(50 deg sine, 2 s: 1.77-2.15 N m) were 1-15 ms transients: a module lands, the floor stops a
joint that is still swinging, and the motor's reflected inertia r^2 (J_rotor + J_gear) =
0.0114 kg m^2 runs on through the backlash and winds the shaft (docs/results.md, ex08); they
scale with the joint's speed at that instant. In a wave three modules long the robot's shape
repeats every third of a period, and every landing of every joint falls at the same point of
that third (x = 0.73-0.80, forwards and backwards alike). So the warp slows the WHOLE robot
to 0.2x its pace around x = 0.75 and plays the rest faster: every joint by the same factor,
so the path in joint space, the order of the contacts and the step are those of the
unwarped wave (per-joint warps, tried before, changed the path and moved the peaks). The
pace elsewhere is evened out halfway (the square root) so that T can be shorter for the same
fastest joint: 2.8 rad/s, below the no-load output speed 9 V / (k_M r) = 3.23 rad/s
(handout 3.2.2-3.2.3).
Why the shape: the step is set by the path, not the speed, and grows with the bend (a plain
sine of 50 / 80 / 85 deg moves 17 / 42 / 48 mm per period); the crest raised and the trough
flattened by the cos(4 pi u) term moves ~78 mm while holding 0.4-0.6 N m between landings.
Shapes flattening the trough further moved 60-100 mm but held 0.8-1.9 N m (a longer
cantilever). The crest, 88 deg, is 2 deg inside the module's +/- 90 deg (handout 3.2.1).
Straight (issue 10): the wavelength is THREE modules, so the two lanes of the chain (m1,
m3, m5 at y = 0; m2, m4, m6 at y = 45 mm) carry the same wave: modules k and k + 3 are in
phase and in opposite lanes, so the friction forces of the two lanes have no net moment about
the vertical (a wave six modules long turned the robot by 33 deg in 10 periods).
Measured 2026-12-16, ex08 (in-process physics, 1 period blend-in + 3 periods each way),
module-variation seeds 1-6: +17.6 ... +17.8 mm/s forwards, -18.4 ... -18.5 mm/s backwards
(the former wave: +9.1 / -10.4); measured shaft torque peak 0.73 / 0.76 / 0.72 / 0.69 / 0.71 /
0.76 N m, planned (inverse dynamics) 0.66 / 0.62 / 0.68 / 0.65 / 0.64 / 0.61 N m: within the
0.85 N m limit with ~0.09 N m to spare (peaks differ by 0.05-0.1 N m between seeds).
ex10 --quick over the bus, seeds 1-3: +18.1 ... +18.2 / -18.4 ... -18.6 mm/s, heading change
+1.5 ... +1.8 deg over the 1.1 m forwards run, +0.1 ... +0.2 deg backwards, lateral drift
+28 ... +31 mm / -3 mm. Odometry from the joint angles reads 1.15-1.18x the true distance:
the feet slip more than with the former wave (1.00).
Design choices, tuned in simulation; not measured on real modules (the joints lag their
command by up to 3.4 deg, ex08 max_tracking_error)."""

DOG_HEADER = """\
Four-beat walk of the four-legged dog (data/robots/dog.toml), handout 3.1 figure 1 and 5.5
("move forward and backwards"). Written by scripts/make_gaits.py (do not edit by hand);
format libdofbox/robot/include/dofbox/robot/robot_gait.hpp.

Each leg swings about its hip, tilted back by 25 deg:
  q_leg(phase) = 25 deg + 20 deg sin(2 pi (phase + offset))     (5 ... 45 deg),
offsets leg_fl 0, leg_rr 1/4, leg_fr 1/2, leg_rl 3/4 (a lateral-sequence walk: each leg a
quarter period after the one before it); the spine joints carry nothing and stay at 0;
24 keyframes, periodic cubic, T = 9 s. A positive angle swings the foot backwards (dog.toml).
The legs have no knee, so no foot is lifted: the dog walks by shifting its weight (a leg
tilted further is shorter, its hinge 112.5 mm above the foot), the more upright legs carrying
the body and gripping while they sweep backwards. Played with the phase reversed
(GaitDirection::backwards) the sequence reverses and so does the walk. The bias is the same
on every leg, so the gait's mirror image (left and right swapped) is the gait half a period
later and the two sides push alike over whole periods.
Torque (issue 10): the former walk (25 deg about upright, 2.5 s) peaked at 1.76-2.20 N m
each time a leg passed upright swinging forwards: its box foot rolled over its flat face and
the floor force chattered. Tilted, no leg passes upright and each foot stays on one edge.
What sets the period then is not a transient: the dog's torques are quasi-static (feet
sliding on the floor, the legs pushing against each other: 0.7-0.8 N m even with the joints
at 0.2-0.3 rad/s), so the peaks fall only slowly with the period: 6 / 8 / 9 / 10 s give a
worst shaft / planned peak of 0.91 / 0.85 (seed 1), 0.81 / 0.82, 0.77 / 0.81, 0.72 / 0.76 N m
(seeds 1-3) at +9.4 / +7.7 / +6.9 / +6.1 mm/s forwards; 9 s keeps the 0.85 N m limit
(data/module.toml) with room. A trot, a pace, a diagonal sequence, no tilt or a time warp
gave 1.0-2.5 N m at useful speeds. Peak joint speed 2 pi 0.35 rad / 9 s = 0.24 rad/s.
Measured 2026-12-16, ex08 full, seeds 1-3: +6.8 / +6.8 / +7.1 mm/s forwards, -7.6 mm/s
backwards; measured shaft torque peak 0.74 / 0.77 / 0.73 N m, planned 0.77 / 0.81 / 0.75 N m.
ex10 --quick, seed 1: heading change +0.8 / -1.0 deg, lateral drift -54 / +8 mm (the former
walk turned +5.7 deg). Slow: the price of the rating for a robot without knees.
Design choices, tuned in simulation; not measured on real modules."""


def shipped_gaits():
    inchworm_speed = peak_joint_speed_rad_s(inchworm_angles_deg, INCHWORM, INCHWORM_PERIOD_S)
    if abs(inchworm_speed - 2.8) > 0.02:
        sys.exit(f"make_gaits.py: the inchworm's fastest joint plans {inchworm_speed:.3f} rad/s, "
                 "not the 2.8 rad/s its header says: change INCHWORM_PERIOD_S or the header")
    return {
        "inchworm_wave.toml": gait_text(INCHWORM_HEADER, "inchworm_wave", "inchworm", INCHWORM_PERIOD_S,
                                        INCHWORM, inchworm_angles_deg, 72),
        "dog_walk.toml": gait_text(DOG_HEADER, "dog_walk", "dog", DOG_PERIOD_S, DOG, dog_angles_deg, 24),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="compare with data/gaits/, write nothing")
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "data" / "gaits")
    args = parser.parse_args()
    status = 0
    for name, text in shipped_gaits().items():
        path = args.out / name
        if args.check:
            shipped = path.read_text() if path.exists() else ""
            if shipped != text:
                diff = difflib.unified_diff(shipped.splitlines(), text.splitlines(), str(path), "make_gaits.py",
                                            lineterm="", n=1)
                print(f"make_gaits.py --check: {path} differs from what the script writes:", file=sys.stderr)
                print("\n".join(list(diff)[:20]), file=sys.stderr)
                status = 1
        else:
            path.write_text(text)
            print(f"wrote {path}")
    return status


if __name__ == "__main__":
    sys.exit(main())
