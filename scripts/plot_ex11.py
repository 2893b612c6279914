#!/usr/bin/env python3
"""Exercise 11: payload displacement against its mass, and the contact force against the
mass with the equation's line (the push needed to slide the payload, mu_payload m g).

    "$(scripts/python_with_matplotlib.sh)" scripts/plot_ex11.py [result-folder]
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import numpy as np  # noqa: E402

import plot_common as pc  # noqa: E402


def main():
    run = pc.load_run(pc.folder_argument("ex11_max_mass", __doc__.splitlines()[0]))
    d = run.data
    r = run.summary["results"]
    p = run.summary["parameters"]
    order = np.argsort(d["mass_kg"])
    m = d["mass_kg"][order] * 1e3
    moved = d["moved"][order] > 0.5
    fig, (ax, axf) = pc.figure(nrows=2, sharex=True, figsize=(8, 8))
    ax.plot(m, d["payload_displacement_m"][order] * 1e3, "-", color="0.6")
    ax.plot(m[moved], d["payload_displacement_m"][order][moved] * 1e3, "o", color="C2", label="moved")
    ax.plot(m[~moved], d["payload_displacement_m"][order][~moved] * 1e3, "x", color="C3", ms=9, label="not moved")
    ax.axhline(p["threshold_m"] * 1e3, color="k", ls=":", label="threshold")
    ax.axvline(r["max_mass"]["value"] * 1e3, color="C2", ls="--", label=f"max mass {r['max_mass']['value'] * 1e3:.0f} g")
    ax.set_xlabel("payload mass [g]")
    ax.set_ylabel(f"payload displacement over {p['periods']:.0f} periods [mm]")
    ax.legend(fontsize=8)
    axf.plot(m, d["contact_force_mean_N"][order], "o-", label="contact force, mean over contact")
    axf.plot(m, d["contact_force_p95_N"][order], "s-", label="contact force, 95th percentile")
    mm = np.linspace(0, max(m) * 1.1, 50)
    axf.plot(mm, p["payload_friction"] * mm * 1e-3 * 9.81, "k--", label="mu_payload m g (needed to slide)")
    fp = r["push_force_max"]["value"]
    axf.axhline(fp, color="C1", ls=":", label=f"F_push_max {fp:.1f} N -> m_eq {r['equation_mass']['value'] * 1e3:.0f} g")
    axf.axhline(p["robot_friction"] * p["robot_mass_kg"] * 9.81, color="C4", ls="-.",
                label="mu_robot m_robot g (static bound)")
    axf.set_xlabel("payload mass [g]")
    axf.set_ylabel("robot-on-payload force x [N]")
    axf.legend(fontsize=7)
    pc.save(fig, run, "max_mass")


if __name__ == "__main__":
    main()
