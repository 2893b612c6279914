#!/usr/bin/env python3
"""Figure of exercise 9 (gait control over the bus): the robot's true position (centre
of mass, simulated bench) and the bus cycle rate against time, coloured by command.

    "$(scripts/python_with_matplotlib.sh)" scripts/plot_ex09.py [result-folder]
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import numpy as np  # noqa: E402

import plot_common as pc  # noqa: E402


def main():
    run = pc.load_run(pc.folder_argument("ex09_gait_control", __doc__.splitlines()[0]))
    d = run.data
    if np.ndim(d["time_s"]) == 0 or len(np.atleast_1d(d["time_s"])) == 0:
        raise SystemExit(f"{run.folder}: no samples (was a plan given with --run?)")
    t = np.atleast_1d(d["time_s"])
    fig, (ax_x, ax_rate) = pc.figure(nrows=2, sharex=True, figsize=(8, 6))
    names = {1.0: "forward", -1.0: "backward", 0.0: "stop"}
    command = np.atleast_1d(d["command"])
    x = np.atleast_1d(d["true_x_m"])
    for value, label in names.items():
        sel = command == value
        if sel.any():
            ax_x.plot(t[sel], 1e3 * x[sel], ".", ms=3, label=label)
            ax_rate.plot(t[sel], np.atleast_1d(d["cycle_rate_Hz"])[sel], ".", ms=3, label=label)
    ax_x.set_ylabel("centre of mass x [mm]")
    ax_x.set_xlabel("time [s]")
    ax_x.set_title("Exercise 9: the robot driven over the bus")
    ax_x.legend()
    ax_x.grid(True, alpha=0.3)
    pc.label_axes(ax_rate, run, "time_s", "cycle_rate_Hz", y_quantity="bus cycle rate")
    ax_rate.grid(True, alpha=0.3)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    pc.save(fig, run, "gait_control")


if __name__ == "__main__":
    main()
