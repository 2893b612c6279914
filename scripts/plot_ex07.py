#!/usr/bin/env python3
"""Exercise 7: side and top view of the robot design (module boxes from the corner
coordinates of data.csv), zero pose and the other poses, with the centre of gravity.

    "$(scripts/python_with_matplotlib.sh)" scripts/plot_ex07.py [result-folder]
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402
from scipy.spatial import ConvexHull  # noqa: E402

import plot_common as pc  # noqa: E402

COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]


def draw(ax, run, pose, a, b):
    d = run.data
    sel = d["pose"] == pose
    for m in np.unique(d["module"][sel]).astype(int):
        s = sel & (d["module"] == m)
        pts = np.column_stack([d[a][s], d[b][s]]) * 1e3
        hull = ConvexHull(pts)
        ax.add_patch(Polygon(pts[hull.vertices], closed=True, alpha=0.45, fc=COLOURS[m % 6], ec="k",
                             label=f"module {m + 1}"))
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.grid(True, alpha=0.3)


def main():
    run = pc.load_run(pc.folder_argument("ex07_robot_design", __doc__.splitlines()[0]))
    cog = np.asarray(run.result("centre_of_gravity")[0]) * 1e3
    mass = run.result("mass")[0]
    fig, (side, top) = pc.figure(nrows=2, figsize=(9, 7))
    draw(side, run, 0, "x_m", "z_m")
    side.plot(cog[0], cog[2], "k+", ms=14, mew=2, label="centre of gravity")
    side.axhline(0.0, color="0.3", lw=1)
    side.set_title(f"{run.summary['parameters']['robot']}: side view, zero pose ({mass:.3f} kg)")
    side.set_xlabel("x [mm]")
    side.set_ylabel("z [mm]")
    side.legend(fontsize=7, loc="upper right", ncol=4)
    draw(top, run, 0, "x_m", "y_m")
    top.plot(cog[0], cog[1], "k+", ms=14, mew=2)
    L, W = run.result("footprint_length")[0] * 1e3, run.result("footprint_width")[0] * 1e3
    top.set_title(f"top view: footprint {L:.0f} x {W:.0f} mm")
    top.set_xlabel("x [mm]")
    top.set_ylabel("y [mm]")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    pc.save(fig, run, "design_views")

    poses = np.unique(run.data["pose"]).astype(int)
    fig, axes = pc.figure(nrows=len(poses), sharex=True, figsize=(9, 2.2 * len(poses)))
    axes = np.atleast_1d(axes)
    for ax, p in zip(axes, poses):
        draw(ax, run, p, "x_m", "z_m")
        ax.axhline(0.0, color="0.3", lw=1)
        t = np.abs(run.result(f"pose{p}_cantilever_torque")[0])
        ax.set_title(f"pose {p}: max cantilever torque {t.max():.2f} N m (limit 1 N m)", fontsize=9)
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("z [mm]")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    pc.save(fig, run, "poses_side")


if __name__ == "__main__":
    main()
