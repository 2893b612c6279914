#!/usr/bin/env python3
"""Independent check of exercise 5 with scipy.signal: from summary.json only (the
exported plant numerator/denominator, the register gains and the tick period) rebuild
the sampled closed loop, and check it is stable, meets the spec (bandwidth >= spec,
overshoot <= spec) and agrees with ex05's predictions.

    /usr/bin/python3 tests/ex05_scipy_check.py RESULT_FOLDER
"""
import json
import sys

import numpy as np
from scipy import signal


def main(folder):
    s = json.load(open(f"{folder}/summary.json"))
    r = {k: v["value"] for k, v in s["results"].items()}
    p = s["parameters"]
    h = r["tick_period_s"]
    num, den = np.atleast_1d(r["plant_numerator"]), np.atleast_1d(r["plant_denominator"])
    # Register gains -> per-tick gains (docs/firmware.md).
    kp = r["KP"] * 2.0 ** -r["KpDivPos"]
    kd = r["KD"] * 2.0 ** -r["KdDivPos"]  # = Kp Td / h
    assert abs(kp - r["Kp"]) < 1e-9 * kp, (kp, r["Kp"])
    assert abs(kd * h / kp - r["Td_s"]) < 1e-9, (kd * h / kp, r["Td_s"])
    # Plant with ZOH, controller C(z) = ((kp + kd) z - kd) / z.
    pz_num, pz_den, _ = signal.cont2discrete((num, den), h, method="zoh")
    pz_num = np.trim_zeros(np.atleast_1d(np.squeeze(pz_num)), "f")
    cz_num, cz_den = np.array([kp + kd, -kd]), np.array([1.0, 0.0])
    ol_num = np.polymul(cz_num, pz_num)
    ol_den = np.polymul(cz_den, pz_den)
    cl_num = ol_num
    cl_den = np.polyadd(ol_den, ol_num)
    poles = np.roots(cl_den)
    assert np.all(np.abs(poles) < 1.0), f"unstable closed loop: poles {poles}"
    # -3 dB bandwidth.
    w = np.linspace(1e-4, np.pi, 200000)
    _, H = signal.freqz(cl_num, cl_den, worN=w)
    mag = np.abs(H) / abs(np.polyval(cl_num, 1.0) / np.polyval(cl_den, 1.0))
    below = np.nonzero(mag < 1 / np.sqrt(2))[0]
    bw = w[below[0]] / (2 * np.pi * h) if below.size else 0.5 / h
    # Unit step, on the tick grid and (for overshoot between ticks) a fine continuous simulation.
    sysd = signal.dlti(cl_num, cl_den, dt=h)
    t, y = signal.dstep(sysd, n=int(0.4 / h))
    y = np.squeeze(y[0])
    overshoot_ticks = max(0.0, (y.max() - 1.0) * 100)
    # Fine simulation: exact plant between ticks, firmware PD at the ticks.
    sub = 16
    sysc = signal.StateSpace(*signal.tf2ss(num, den))
    sysc_d = sysc.to_discrete(h / sub, method="zoh")
    x = np.zeros((sysc_d.A.shape[0], 1))
    e_prev, ys = 0.0, []
    for k in range(int(0.4 / h)):
        yk = float((sysc_d.C @ x).item())
        e = 1.0 - yk
        u = kp * e + kd * (e - e_prev)
        e_prev = e
        for _ in range(sub):
            ys.append(float((sysc_d.C @ x).item()))
            x = sysc_d.A @ x + sysc_d.B * u
    ys = np.array(ys)
    tf = np.arange(ys.size) * h / sub
    overshoot = max(0.0, (ys.max() - 1.0) * 100)
    t10 = tf[np.argmax(ys >= 0.1)]
    t90 = tf[np.argmax(ys >= 0.9)]
    rise = t90 - t10
    sse = 1.0 - ys[-int(0.05 / (h / sub)):].mean()

    print(f"scipy: bandwidth {bw:.3f} Hz (ex05 {r['predicted_bandwidth_hz']:.3f}), overshoot {overshoot:.3f} % "
          f"(at ticks {overshoot_ticks:.3f}; ex05 {r['predicted_overshoot_pct']:.3f}), rise {rise*1e3:.3f} ms "
          f"(ex05 {r['predicted_rise_time_s']*1e3:.3f}), ss error {sse:.2e}, poles {np.round(poles, 4)}")
    failures = []
    if bw < p["bandwidth_spec_Hz"]:
        failures.append(f"bandwidth {bw:.2f} Hz < spec {p['bandwidth_spec_Hz']} Hz")
    if overshoot > p["overshoot_spec_pct"]:
        failures.append(f"overshoot {overshoot:.2f} % > spec {p['overshoot_spec_pct']} %")
    if abs(bw - r["predicted_bandwidth_hz"]) > 0.01 * r["predicted_bandwidth_hz"]:
        failures.append(f"bandwidth {bw:.3f} differs from ex05's {r['predicted_bandwidth_hz']:.3f} by > 1 %")
    if abs(overshoot - r["predicted_overshoot_pct"]) > 0.5:
        failures.append(f"overshoot {overshoot:.3f} differs from ex05's {r['predicted_overshoot_pct']:.3f} by > 0.5 points")
    if abs(rise - r["predicted_rise_time_s"]) > 0.02 * r["predicted_rise_time_s"] + h / sub:
        failures.append(f"rise time {rise:.5f} differs from ex05's {r['predicted_rise_time_s']:.5f} by > 2 %")
    if abs(sse) > 1e-3:
        failures.append(f"steady-state error {sse} (a type-1 loop has none)")
    if failures:
        print("FAIL: " + "; ".join(failures))
        return 1
    print("OK: the quantised PD meets the spec and ex05's predictions")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
