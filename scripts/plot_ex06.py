#!/usr/bin/env python3
"""Exercise 6: measured step responses of every amplitude, normalised, overlaid with
ex05's linear prediction and the saturating prediction (as the handout's plot_step.m),
and the figures of merit against the amplitude. Writes figures/step_responses.png and
figures/step_metrics.png.

    "$(scripts/python_with_matplotlib.sh)" scripts/plot_ex06.py [result-folder]
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import numpy as np  # noqa: E402

import plot_common as pc  # noqa: E402


def main():
    run = pc.load_run(pc.folder_argument("ex06_step_response", __doc__.splitlines()[0]))
    d = run.data
    amps = np.unique(d["amplitude_counts"])
    fig, ax = pc.figure(figsize=(9, 6))
    for i, a in enumerate(amps):
        sel = d["amplitude_counts"] == a
        t = d["tick_time_s"][sel]
        y = d["position_counts"][sel]
        target = d["setpoint_counts"][sel][0]
        start = y[0]  # where the module rested before the step
        color = f"C{i}"
        ax.step(t, (y - start) / (target - start), where="post", color=color, label=f"{a:.0f} counts measured")
        ax.plot(t, (d["predicted_saturating_counts"][sel] - start) / (target - start), ":", color=color, linewidth=1.2)
        if i == 0:
            ax.plot(t, (d["predicted_linear_counts"][sel] - start) / (target - start), "k--", linewidth=1.5,
                    label="ex05 linear prediction")
    ax.plot([], [], "k:", label="prediction with PWM limit (per amplitude)")
    ax.set_xlim(-0.01, min(0.3, d["tick_time_s"].max()))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title("Closed-loop position steps, normalised")
    ax.set_xlabel("time since the step tick [s]")
    ax.set_ylabel("(position - start) / step [-]")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    pc.save(fig, run, "step_responses")

    a = np.atleast_1d(run.result("amplitude_counts")[0])
    fig, (ax_b, ax_r) = pc.figure(nrows=2, sharex=True, figsize=(8, 7))
    ax_b.semilogx(a, run.result("bandwidth_hz")[0], "o-", label="measured (first order, 63 %)")
    ax_b.semilogx(a, run.result("predicted_bandwidth_hz")[0], "k--", label="ex05 linear prediction")
    ax_b.semilogx(a, run.result("saturating_bandwidth_hz")[0], "s:", label="prediction with PWM limit")
    ax_b.set_ylabel("bandwidth [Hz]")
    ax_r.semilogx(a, np.array(run.result("rise_time_s")[0], dtype=float) * 1e3, "o-", label="measured")
    ax_r.semilogx(a, np.array(run.result("predicted_rise_time_s")[0], dtype=float) * 1e3, "k--", label="linear")
    ax_r.semilogx(a, np.array(run.result("saturating_rise_time_s")[0], dtype=float) * 1e3, "s:", label="PWM limit")
    ax_r.set_ylabel("rise time 10-90 % [ms]")
    ax_r.set_xlabel("step amplitude [counts]")
    ax_b.set_xlabel("step amplitude [counts]")
    for x in (ax_b, ax_r):
        x.grid(True, which="both", alpha=0.3)
        x.legend(fontsize=8)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    pc.save(fig, run, "step_metrics")


if __name__ == "__main__":
    main()
