#!/usr/bin/env python3
"""Drives the dashboard's page in headless Chromium as a student would, and checks it.

  browser_dashboard.py URL --ex05 SUMMARY [--screenshot OUT.png]     the full check
  browser_dashboard.py URL --busy-holder PID                          the port-taken check

Chromium is driven through its DevTools protocol over a pipe (--remote-debugging-pipe:
NUL-terminated JSON on file descriptors 3 and 4), so only the standard library is
needed. The full check: the page opens, the plots update, the CSV export holds what is
on screen, pause freezes it; ex05's gains and position mode are set through the page's
own inputs and buttons, a step is run and its rise time read back from the page and
compared with the model's; bad input (an out-of-range gain, an unknown register, a
malformed message, a burst of 1000 messages) is refused in words and leaves the module
as it was; a second page only watches; when the controlling page closes, every motor
is off. Each failure is one line on stderr and exit 1.
"""
import argparse
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-extensions", "--window-size=1280,900", "--remote-debugging-pipe"]


def fail(message):
    print(f"browser_dashboard: {message}", file=sys.stderr)
    sys.exit(1)


class Browser:
    """Chromium with a DevTools pipe; one call at a time."""

    def __init__(self):
        exe = shutil.which("chromium") or shutil.which("chromium-browser")
        if not exe:
            fail("chromium not installed (scripts/install-deps.sh installs it)")
        self.profile = tempfile.mkdtemp(prefix="dashboard-chromium-")
        to_chrome_r, self.to_chrome = os.pipe()
        self.from_chrome, from_chrome_w = os.pipe()

        # Chromium reads the protocol on fd 3 and writes on fd 4: the shell puts the
        # pipes' ends there and becomes Chromium.
        command = [exe, *FLAGS, f"--user-data-dir={self.profile}", "about:blank"]
        self.proc = subprocess.Popen(["/bin/sh", "-c", f'exec "$@" 3<&{to_chrome_r} 4>&{from_chrome_w}', "sh", *command],
                                     pass_fds=(to_chrome_r, from_chrome_w),
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self.next_id = 0
        self.buffer = b""
        self.events = []

    def call(self, method, session=None, **params):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self.to_chrome, json.dumps(message).encode() + b"\0")
        while True:
            while b"\0" not in self.buffer:
                chunk = os.read(self.from_chrome, 1 << 20)
                if not chunk:
                    fail(f"Chromium closed its DevTools pipe during {method}")
                self.buffer += chunk
            raw, self.buffer = self.buffer.split(b"\0", 1)
            reply = json.loads(raw)
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    fail(f"DevTools {method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def open_page(self, url):
        target = self.call("Target.createTarget", url=url)["targetId"]
        session = self.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        self.call("Runtime.enable", session)
        return target, session

    def close(self):
        try:
            self.proc.terminate()
            self.proc.wait(timeout=10)
        except Exception:
            self.proc.kill()
        shutil.rmtree(self.profile, ignore_errors=True)


class Page:
    def __init__(self, browser, url):
        self.browser = browser
        self.target, self.session = browser.open_page(url)

    def js(self, expression, timeout_s=20):
        """The value of an expression (awaited when it is a promise)."""
        result = self.browser.call("Runtime.evaluate", self.session, expression=expression, awaitPromise=True,
                                   returnByValue=True, timeout=int(timeout_s * 1000))
        if "exceptionDetails" in result:
            fail(f"page script failed: {expression[:120]}: {result['exceptionDetails'].get('exception', {}).get('description', result['exceptionDetails'])}")
        return result["result"].get("value")

    def wait_for(self, expression, what, timeout_s=20):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            value = self.js(f"(() => {{ try {{ return {expression}; }} catch (e) {{ return null; }} }})()")
            if value:
                return value
            time.sleep(0.1)
        fail(f"{what}: not within {timeout_s} s")

    def close(self):
        self.browser.call("Target.closeTarget", targetId=self.target)


def registers(page, module):
    """The module's registers as the server reads them back (a fresh refresh)."""
    reply = page.js("window.dashboard.send({type: 'refresh'})")
    if reply.get("type") != "registers":
        fail(f"refresh: {reply}")
    return reply["modules"][module]


def set_through_the_page(page, register, value):
    """Types `value` into the register's row and presses its Set button; returns the logged line."""
    before = page.js("window.dashboard.state.log.length")
    page.js(f"""(() => {{
      const row = document.querySelector('#registers tr[data-register="{register}"]');
      const input = row.querySelector('input, select');
      input.value = {json.dumps(value)};
      row.querySelector('button').click();
    }})()""")
    page.wait_for(f"window.dashboard.state.log.length > {before}", f"the reply to setting {register} = {value}")
    return page.js(f"window.dashboard.state.log[{before}]")


def full_check(url, ex05_summary, screenshot):
    ex05 = json.load(open(ex05_summary))["results"]
    gains = {k: int(ex05[k]["value"]) for k in ("KP", "KpDivPos", "KD", "KdDivPos")}
    plant_k = ex05["plant_K"]["value"]  # counts / (PWM s)
    browser = Browser()
    try:
        page = Page(browser, url)
        page.wait_for("window.dashboard && window.dashboard.state.modules.length > 0", "the hello with the modules")
        modules = page.js("window.dashboard.state.modules")
        if len(modules) != 6:
            fail(f"expected the six modules of the simulated bench, the page shows {modules}")
        if "holds the controls" not in page.js("document.getElementById('role').textContent"):
            fail("the first page does not hold the controls")
        # The plots update: samples arrive and the drawn x range moves on.
        page.wait_for("window.dashboard.state.samplesReceived > 20", "the first samples")
        x1 = page.wait_for("window.dashboard.state.shown && window.dashboard.state.shown.t.length > 0 && "
                           "window.dashboard.state.shown.t.slice(-1)[0]", "a drawn plot")
        n1 = page.js("window.dashboard.state.samplesReceived")
        t1 = time.monotonic()
        time.sleep(1.5)
        n2 = page.js("window.dashboard.state.samplesReceived")
        rate = (n2 - n1) / (time.monotonic() - t1)
        x2 = page.js("window.dashboard.state.shown.t.slice(-1)[0]")
        if not x2 > x1:
            fail(f"the plots did not move on: newest drawn time {x1} then {x2}")
        if rate < 10:
            fail(f"only {rate:.1f} samples/s per module reached the page")
        canvases = page.js("document.querySelectorAll('#plots canvas').length")
        if canvases < 4:
            fail(f"expected a canvas per plot (4), found {canvases}")
        # CSV export of what is on screen.
        csv_text, shown_rows = page.js("[window.dashboard.csvText(), window.dashboard.state.shown.t.length]")
        csv = csv_text.splitlines()
        header = csv[0].split(",")
        if header[0] != "time_s" or len(header) != 1 + 4 * 6 or "0x10_position_deg" not in header:
            fail(f"CSV header: {header}")
        if len(csv) < 10 or any(len(line.split(",")) != len(header) for line in csv[1:]):
            fail(f"CSV: {len(csv)} lines, or rows of the wrong width")
        if len(csv) - 1 != shown_rows:
            fail(f"CSV has {len(csv) - 1} rows, the screen shows {shown_rows} samples")
        # Pause freezes the plots while samples keep arriving.
        page.js("document.getElementById('pause').click()")
        frozen = page.js("window.dashboard.state.shown.t.slice(-1)[0]")
        n_paused = page.js("window.dashboard.state.samplesReceived")
        time.sleep(0.6)
        if page.js("window.dashboard.state.shown.t.slice(-1)[0]") != frozen:
            fail("pause did not freeze the plots")
        if page.js("window.dashboard.state.samplesReceived") <= n_paused:
            fail("samples stopped arriving while paused")
        page.js("document.getElementById('pause').click()")

        # ex05's gains and position mode through the page's own inputs.
        module = "0x10"
        for name, value in gains.items():
            line = set_through_the_page(page, name, str(value))
            if line["refused"] or f"read back raw {value}" not in line["text"]:
                fail(f"setting {name} = {value}: {line}")
        line = set_through_the_page(page, "mode", "position")
        if line["refused"] or "holding where it stands" not in line["text"]:
            fail(f"position mode: {line}")
        before = registers(page, module)

        # The step: its captured rise time read back from the page.
        page.js("document.getElementById('step-size').value = '10deg'; "
                "document.getElementById('step-duration').value = '0.4s'; "
                "document.getElementById('step-run').click()")
        page.wait_for("window.dashboard.state.lastStep", "the step result", timeout_s=30)
        rise_text = page.wait_for("document.getElementById('rise-measured').textContent.endsWith('ms') && "
                                  "document.getElementById('rise-measured').textContent", "the rise time on the page")
        model_text = page.js("document.getElementById('rise-model').textContent")
        rise_ms = float(rise_text.split()[0])
        model_ms = float(model_text.split()[0])
        # A hand bound, independent of the simulation: 80 % of the step cannot be
        # covered faster than at full PWM (127) on a plant twice as fast as ex05's.
        step_counts = round(10.0 / (90.0 / 768))
        fastest_ms = 1e3 * 0.8 * step_counts / (2 * plant_k * 127)
        if not fastest_ms < rise_ms < 400.0:
            fail(f"rise time {rise_text}: outside [{fastest_ms:.1f} ms (full PWM, plant 2 x ex05's), 400 ms (the recording)]")
        if abs(rise_ms - model_ms) > 0.5 * model_ms:
            fail(f"rise time {rise_text} far from the model's {model_text}")
        status = page.js("document.getElementById('step-status').textContent")
        if "ok" not in status:
            fail(f"step status: {status}")
        model_source = page.js("document.getElementById('step-model').textContent")
        if "ex05_pd_design" not in model_source:
            fail(f"the prediction is not ex05's model: {model_source}")
        step_points = page.js("window.dashboard.state.stepChart.data[1].length")
        if step_points < 50:
            fail(f"the step plot has only {step_points} points")
        after_step = registers(page, module)
        expected_target = before["position_setpoint_deg"] + 10.0
        if abs(after_step["position_setpoint_deg"] - expected_target) > 0.2:
            fail(f"after the step the setpoint is {after_step['position_setpoint_deg']}, expected {expected_target}")
        held = {k: after_step[k] for k in ("mode", "KP", "KpDivPos", "KD", "KdDivPos", "KI", "KiDivPos", "pwm_limit",
                                           "position_setpoint_deg", "watchdog_ms")}

        # Bad input: refused in words, the module as it was.
        line = set_through_the_page(page, "KP", "40000")
        if not line["refused"] or "outside the register's limits [0, 32767]" not in line["text"]:
            fail(f"an out-of-range gain: {line}")
        line = set_through_the_page(page, "position_setpoint", "30 furlongs")
        if not line["refused"] or "unknown unit 'furlongs'" not in line["text"]:
            fail(f"an unknown unit: {line}")
        for request, wanted in [
            ({"type": "set", "module": module, "register": "Kp_gain", "value": "3"}, "Kp_gain"),
            ({"type": "set", "module": module, "register": "watchdog_timeout", "value": "0"}, "not written from the dashboard"),
            ({"type": "set", "module": "0x33", "register": "KP", "value": "3"}, "not on this bus"),
            ({"type": "step", "module": module, "size": "0deg", "duration": "0.4"}, "step size"),
        ]:
            reply = page.js(f"window.dashboard.send({json.dumps(request)})")
            if reply.get("type") != "refused" or wanted not in reply.get("error", ""):
                fail(f"{request}: expected a refusal naming '{wanted}', got {reply}")
        refused_before = page.js("window.dashboard.state.log.filter(l => l.refused).length")
        page.js("window.dashboard.sendRaw('{\"type\": \"set\", module')")
        page.wait_for(f"window.dashboard.state.log.filter(l => l.refused).length > {refused_before}", "the malformed message's refusal")
        if "message is not JSON" not in page.js("window.dashboard.state.log.filter(l => l.refused).slice(-1)[0].text"):
            fail("a malformed message is not refused as such")
        # A burst of 1000 bad messages: 1000 refusals, some for the rate; the bench keeps going.
        refused_before = page.js("window.dashboard.state.log.filter(l => l.refused).length")
        page.js("""(() => {
          const bad = ['{oops', JSON.stringify({type: 'set', module: '0x10', register: 'KP', value: '99999'}),
                       JSON.stringify({type: 'set', module: '0x10', register: 'nonsense', value: '1'}),
                       JSON.stringify({type: 'jump'})];
          for (let i = 0; i < 1000; i++) window.dashboard.sendRaw(bad[i % bad.length]);
        })()""")
        page.wait_for(f"window.dashboard.state.log.filter(l => l.refused).length >= {refused_before} + 1000",
                      "a refusal for each of the 1000 messages", timeout_s=30)
        burst = page.js(f"window.dashboard.state.log.filter(l => l.refused).slice({refused_before}).map(l => l.text)")
        if not any("too many messages" in t for t in burst):
            fail("the burst was not rate-limited")
        if not any("message is not JSON" in t for t in burst) or not any("nonsense" in t for t in burst):
            fail("the burst's refusals do not say what was wrong")
        n_burst = page.js("window.dashboard.state.samplesReceived")
        page.wait_for(f"window.dashboard.state.samplesReceived > {n_burst} + 20", "samples after the burst")
        time.sleep(1.2)  # the token bucket refills
        now = registers(page, module)
        changed = {k: (held[k], now[k]) for k in held if abs(now[k] - held[k]) > 1e-9}
        if changed:
            fail(f"bad input changed the module: {changed}")

        if screenshot:
            # The whole page, the step response included.
            height = page.js("Math.ceil(document.documentElement.scrollHeight)")
            browser.call("Emulation.setDeviceMetricsOverride", page.session, width=1280, height=min(height, 1600),
                         deviceScaleFactor=1, mobile=False)
            time.sleep(0.5)
            shot = browser.call("Page.captureScreenshot", page.session, format="png")["data"]
            browser.call("Emulation.clearDeviceMetricsOverride", page.session)
            with open(screenshot, "wb") as f:
                f.write(base64.b64decode(shot))

        # A second page watches only.
        viewer = Page(browser, url)
        viewer.wait_for("window.dashboard && window.dashboard.state.modules.length > 0", "the second page's hello")
        viewer.wait_for("document.getElementById('role').textContent.includes('view only')", "the second page as viewer")
        reply = viewer.js("window.dashboard.send({type: 'set', module: '0x10', register: 'KP', value: '5'})")
        if reply.get("type") != "refused" or "view only" not in reply.get("error", ""):
            fail(f"a viewer's write: {reply}")
        # Closing the controlling page stops every motor; the viewer takes the controls.
        page.close()
        viewer.wait_for("document.getElementById('role').textContent.includes('holds the controls')",
                        "the viewer taking over the controls")
        viewer.wait_for("window.dashboard.state.registers['0x10'] && window.dashboard.state.registers['0x10'].mode === 0",
                        "module 0x10 off after the page closed")
        modes = viewer.js("Object.values(window.dashboard.state.registers).map(r => r.mode)")
        if any(m != 0 for m in modes):
            fail(f"motors still on after the page closed: modes {modes}")
        viewer.close()
        print(f"browser_dashboard: ok: {rate:.0f} samples/s per module on the page, step rise time {rise_text} "
              f"(model {model_text}), {len(burst)} refusals for the burst")
    finally:
        browser.close()


def busy_check(url, holder):
    browser = Browser()
    try:
        page = Page(browser, url)
        text = page.wait_for("!document.getElementById('port-status').hidden && "
                             "document.getElementById('port-status').textContent", "the port's holder on the page")
        if f"PID {holder} (sleep)" not in text:
            fail(f"the page does not name the holder PID {holder}: {text}")
        print(f"browser_dashboard: ok: the page shows: {text}")
        os.kill(holder, 9)
        page.wait_for("window.dashboard.state.modules.length > 0", "the bench once the port is free", timeout_s=20)
        print("browser_dashboard: ok: the bench opened once the holder left")
    finally:
        browser.close()


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("url")
    parser.add_argument("--ex05")
    parser.add_argument("--screenshot")
    parser.add_argument("--busy-holder", type=int)
    a = parser.parse_args()
    if a.busy_holder:
        busy_check(a.url, a.busy_holder)
    else:
        full_check(a.url, a.ex05, a.screenshot)


if __name__ == "__main__":
    main()
