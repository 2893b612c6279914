#!/usr/bin/env python3
"""Exercise 8: joint angles over time (commanded and reached, forwards and backwards),
measured shaft torques beside the torques the planned trajectory needs (inverse
dynamics of the plan), with the module's torque rating, and the movement sequence as a
side-view drawing at t = 0, T/8, ..., T (joints as dots, joined modules linked, floor
contacts marked); the program itself renders it as figures/film_strip_*.png.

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

        sequence_figure(run, names, s, period, label)


# Module geometry in the side view (handout 3.2.1): 45 mm wide, the hinge 112.5 mm up
# the module's 135 mm length from its base (dofbox/robot/robot_description.hpp).
WIDTH_MM = 45.0
HINGE_FRACTION = 112.5 / 135.0
CONTACT_MM = 3.0     # a box corner this close to the floor touches it
LINK_MM = 25.0       # two modules' points this close in the side view are joined


def side_view(d, s, i, names):
    """Per module at sample i: base and top face centres (a, b), the hinge point and the
    box's four corners in the side view (x, z) [mm]."""
    out = []
    for m in names:
        a = np.array([d[f"{m}_xa_m"][s][i], d[f"{m}_za_m"][s][i]]) * 1e3
        b = np.array([d[f"{m}_xb_m"][s][i], d[f"{m}_zb_m"][s][i]]) * 1e3
        axis = b - a
        length = np.hypot(*axis)
        u = axis / length if length > 1e-9 else np.array([0.0, 1.0])
        n = np.array([-u[1], u[0]]) * WIDTH_MM / 2
        corners = np.array([a + n, b + n, b - n, a - n])
        out.append({"a": a, "b": b, "hinge": a + HINGE_FRACTION * axis, "corners": corners})
    return out


def sequence_figure(run, names, s, period, label):
    """The movement sequence: the robot's side view at t = 0, T/8, ..., T of the first
    period, one row each, rows far enough apart not to touch; each module its box
    outline and centre line, joints as dots, joined modules linked, floor contacts
    marked with a triangle."""
    d = run.data
    t = d["time_s"][s]
    phases = np.linspace(0.0, 1.0, 9)
    poses = [side_view(d, s, int(np.argmin(np.abs(t - ph * period))), names) for ph in phases]
    z_top = max(c["corners"][:, 1].max() for p in poses for c in p)
    z_bottom = min(0.0, min(c["corners"][:, 1].min() for p in poses for c in p))
    row = (z_top - z_bottom) + 40.0
    x_all = np.concatenate([c["corners"][:, 0] for p in poses for c in p])
    fig, ax = pc.figure(figsize=(9, 1.0 + 0.011 * row * len(phases)))
    contact_labelled = False
    for k, (ph, pose) in enumerate(zip(phases, poses)):
        off = -k * row
        ax.axhline(off, color="0.55", lw=0.8)
        for j, c in enumerate(pose):
            box = c["corners"] + [0.0, off]
            ax.fill(box[:, 0], box[:, 1], fc=f"C{j}", alpha=0.25, ec=f"C{j}", lw=1.0)
            ax.plot([c["a"][0], c["b"][0]], [c["a"][1] + off, c["b"][1] + off], "-", color=f"C{j}", lw=3,
                    solid_capstyle="round", label=names[j] if k == 0 else None)
            low = box[box[:, 1] - off < CONTACT_MM]
            if len(low):
                ax.plot(low[:, 0], np.full(len(low), off - 4.0), "k^", ms=5,
                        label=None if contact_labelled else "floor contact")
                contact_labelled = True
        # Joined modules: a point (end or hinge) of one close to a point of the next.
        for j in range(len(pose)):
            for jj in range(j + 1, len(pose)):
                best = None
                for p in (pose[j]["a"], pose[j]["b"], pose[j]["hinge"]):
                    for q in (pose[jj]["a"], pose[jj]["b"], pose[jj]["hinge"]):
                        dist = np.hypot(*(p - q))
                        if dist < LINK_MM and (best is None or dist < best[0]):
                            best = (dist, p, q)
                if best is not None:
                    ax.plot([best[1][0], best[2][0]], [best[1][1] + off, best[2][1] + off], "k-", lw=1.5)
        hinge = np.array([c["hinge"] for c in pose])
        ax.plot(hinge[:, 0], hinge[:, 1] + off, "o", mfc="white", mec="k", mew=1.5, ms=7,
                label="joint (hinge axis)" if k == 0 else None)
        ax.text(x_all.min() - 15, off + 0.5 * (z_top - z_bottom), f"t = {ph * 8:.0f}/8 T", fontsize=8,
                ha="right", va="center")
    ax.set_xlim(x_all.min() - 90, x_all.max() + 20)
    ax.set_ylim(-(len(phases) - 1) * row - 20 + z_bottom, z_top + 25)
    ax.set_title(f"movement sequence, {label}: side view at t = 0 ... T (T = {period:g} s), "
                 f"rows {row:.0f} mm apart", fontsize=9)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("z [mm] (each row on its own floor line)")
    ax.set_aspect("equal")
    ax.plot([], [], "k-", lw=1.5, label="joined modules")
    fig.tight_layout(rect=(0, 0.03, 0.82, 1))
    fig.legend(*ax.get_legend_handles_labels(), fontsize=7, loc="upper left", bbox_to_anchor=(0.83, 0.95),
               frameon=False)
    pc.save(fig, run, f"sequence_{label}")


if __name__ == "__main__":
    main()
