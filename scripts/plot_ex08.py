#!/usr/bin/env python3
"""Exercise 8: joint angles over time (commanded and reached, forwards and backwards),
measured shaft torques beside the torques the planned trajectory needs (inverse
dynamics of the plan), with the module's torque rating, and the movement sequence as
stick figures at several phases.

    "$(scripts/python_with_matplotlib.sh)" scripts/plot_ex08.py [result-folder]
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import numpy as np  # noqa: E402

import plot_common as pc  # noqa: E402


def modules(run):
    return [c[: -len("_cmd_rad")] for c in run.columns if c.endswith("_cmd_rad")]


def main():
    run = pc.load_run(pc.folder_argument("ex08_joint_trajectory", __doc__.splitlines()[0]))
    d = run.data
    names = modules(run)
    params = run.summary["parameters"]
    results = run.summary.get("results", {})
    period = params["period_s"]
    rating = params.get("torque_rating_Nm", 1.0)
    # The limit a gait must keep: the rating less the required margin (data/module.toml).
    limit = (1.0 - params.get("required_torque_margin", 0.0)) * rating

    def result(name):
        return results[name]["value"] if name in results else float("nan")

    for direction, label in ((0, "forwards"), (1, "backwards")):
        s = d["direction"] == direction
        fig, axes = pc.figure(nrows=1 + len(names), sharex=True, figsize=(9, 3.2 + 1.25 * len(names)),
                              gridspec_kw={"height_ratios": [2.5] + [1] * len(names)})
        ax = axes[0]
        for i, m in enumerate(names):
            c = f"C{i}"
            ax.plot(d["time_s"][s], np.degrees(d[f"{m}_cmd_rad"][s]), "--", color=c, lw=1)
            ax.plot(d["time_s"][s], np.degrees(d[f"{m}_angle_rad"][s]), color=c, label=m)
        ax.axhline(90, color="0.5", ls=":")
        ax.axhline(-90, color="0.5", ls=":")
        ax.set_title(f"gait {params['gait']}, {label}: commanded (dashed) and reached angles")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("joint angle [deg]")
        ax.legend(fontsize=7, ncol=6)
        peak_dir = result("max_shaft_torque_direction")
        peak_joint = result("max_shaft_torque_joint")
        for i, m in enumerate(names):
            axt = axes[1 + i]
            c = f"C{i}"
            axt.plot(d["time_s"][s], d[f"{m}_torque_shaft_Nm"][s], color=c, lw=0.8, label="measured shaft")
            axt.plot(d["time_s"][s], d[f"{m}_torque_plan_Nm"][s], "--", color="k", lw=0.8,
                     label="planned (inverse dynamics)")
            axt.axhline(rating, color="r", ls=":", lw=1)
            axt.axhline(-rating, color="r", ls=":", lw=1)
            if limit < rating:
                axt.axhline(limit, color="darkorange", ls="--", lw=0.8)
                axt.axhline(-limit, color="darkorange", ls="--", lw=0.8)
            if peak_dir == direction and peak_joint == i + 1:
                axt.plot([result("max_shaft_torque_time")], [0.0], "rv", ms=6)
                axt.text(result("max_shaft_torque_time"), 0.1 * rating,
                         f" peak {result('max_shaft_torque'):.2f} N m", color="r", fontsize=7)
            # Wide enough for the largest peak of any joint, so a peak beyond the rating is
            # drawn, not clipped at the frame (the shipped gaits reach ~1.8 N m, issue 10).
            lim = max(1.3 * rating, 1.1 * result("max_shaft_torque"), 1.1 * result("max_planned_torque"))
            axt.set_ylim(-lim, lim)
            axt.set_ylabel(f"{m} [N m]", fontsize=8)
            axt.set_xlabel("time [s]")
            axt.grid(True, alpha=0.3)
            if i == 0:
                axt.legend(fontsize=7, ncol=2, loc="upper right")
                axt.set_title(
                    f"joint torque: measured shaft (solid) and needed by the plan (dashed); rating +/-{rating:g} N m "
                    f"dotted red, limit +/-{limit:.2f} N m (less the margin) dashed orange;\ncorrelation {result('torque_correlation'):.2f}, rms difference "
                    f"{result('rms_torque_difference'):.3f} N m, peak {result('max_shaft_torque'):.2f} N m",
                    fontsize=8)
        ax.grid(True, alpha=0.3)
        fig.tight_layout(rect=(0, 0.03, 1, 1))
        pc.save(fig, run, f"joint_angles_{label}")

        # Stick figures: each module a segment between its two ends, at 8 phases of the
        # first period, stacked with a vertical offset.
        fig, ax = pc.figure(figsize=(9, 8))
        t = d["time_s"][s]
        for k, phase in enumerate(np.linspace(0.0, 1.0, 9)):
            i = int(np.argmin(np.abs(t - phase * period)))
            offset = -k * 120.0
            for j, m in enumerate(names):
                xa, za = d[f"{m}_xa_m"][s][i] * 1e3, d[f"{m}_za_m"][s][i] * 1e3
                xb, zb = d[f"{m}_xb_m"][s][i] * 1e3, d[f"{m}_zb_m"][s][i] * 1e3
                ax.plot([xa, xb], [za + offset, zb + offset], "-o", color=f"C{j}", lw=4, ms=3)
            ax.axhline(offset, color="0.7", lw=0.8)
            ax.text(ax.get_xlim()[0] if k else xa - 80, offset + 60, f"t = {phase:.3g} T", fontsize=8)
        ax.set_title(f"movement sequence, {label} (side view, one period T = {period:g} s, rows offset by 120 mm)")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("z [mm] (offset per row)")
        ax.set_aspect("equal")
        fig.tight_layout(rect=(0, 0.03, 1, 1))
        pc.save(fig, run, f"sequence_{label}")


if __name__ == "__main__":
    main()
