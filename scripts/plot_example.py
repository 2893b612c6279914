#!/usr/bin/env python3
"""Worked example of a plot script: the fake exercise ex00_example (a sampled sine
written by the C++ tests). Reads data.csv, data.mat and summary.json of the run and
writes figures/position.png. Run with an interpreter that has matplotlib:

    "$(scripts/python_with_matplotlib.sh)" scripts/plot_example.py [result-folder]
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import numpy as np  # noqa: E402

import plot_common as pc  # noqa: E402


def main():
    run = pc.load_run(pc.folder_argument("ex00_example", __doc__.splitlines()[0]))
    t = run.data["time_s"]
    position = run.data["position_rad"]
    # data.mat holds the same numbers as data.csv.
    if run.mat is not None and not np.array_equal(run.mat["position_rad"], position):
        raise SystemExit(f"{run.folder}: data.mat and data.csv differ")

    fig, (ax_pos, ax_cur) = pc.figure(nrows=2, sharex=True, figsize=(8, 6))
    ax_pos.plot(t, position, ".-", label="measured")
    if run.summary is not None:
        amplitude, unit = run.result("amplitude")
        frequency = run.summary["parameters"]["frequency_Hz"]
        ax_pos.axhline(amplitude, color="0.6", linestyle="--",
                       label=f"amplitude {amplitude:g} {pc.display_unit(unit)}")
        ax_pos.set_title(f"Example: sine at {frequency:g} Hz")
    ax_pos.legend(loc="upper right")
    pc.label_axes(ax_pos, run, "time_s", "position_rad", y_quantity="position")
    ax_cur.plot(t, run.data["current_A"], color="tab:red")
    pc.label_axes(ax_cur, run, "time_s", "current_A")
    for ax in (ax_pos, ax_cur):
        ax.grid(True, alpha=0.3)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    pc.save(fig, run, "position")


if __name__ == "__main__":
    main()
