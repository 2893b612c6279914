"""The bench fault suite's driver: runs an exercise against dofbox-sim's pseudo-terminal
as a person at the bench would (fixture actions on the control channel, ruler readings,
typed numbers), stops it at a chosen prompt - SIGKILL, SIGINT or end of input - and
checks what the issue asks of a program that ends there:
  * data: data.csv holds every row it held at the prompt (the typed readings among
    them); after SIGINT summary.json says "interrupted" with the reason, after end of
    input "failed" ("end of input while asking for ..."), exit codes 130 and 1;
  * motors: after SIGKILL every module's mode (read from dofbox-sim's firmware through
    the control channel, which feeds no watchdog) is 0 within the watchdog time plus
    one cycle of the simulator; after SIGINT / end of input at once.
Usage: bench_faults.py CONTROL_SOCKET OUT_ROOT EXERCISE_NAME SCENARIOS -- PROGRAM ARGS...
SCENARIOS: comma-separated SIGNAL@N (kill, int, eof; N = the N-th prompt, from 1), e.g.
"kill@1,int@3". Prints one line per scenario with the measured times."""
import csv
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scripted_operator import ACTIONS, RULER, ROD_LENGTH_M  # noqa: E402

WATCHDOG_S = 0.5       # kBenchWatchdogTimeout_s (bus/module_commands.hpp)
SIM_CYCLE_S = 0.1      # dofbox-sim's idle loop: the modules are caught up at least this often
ENTER = "press Enter when done: "
NUMBER = re.compile(r"\[([^\]]*)\]: $")
TYPED_CM = "7.5"       # what the person types at a distance prompt (cm, s or deg alike)


def control(path, command):
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
        s.settimeout(5)
        s.connect(path)
        s.sendall((command + "\n").encode())
        reply = b""
        while not reply.endswith(b"\n"):
            chunk = s.recv(4096)
            if not chunk:
                break
            reply += chunk
    reply = reply.decode().strip()
    if not reply.startswith("ok"):
        raise SystemExit(f"control '{command}' failed: {reply}")
    return reply


def modes(path):
    words = control(path, "modes").split()[2:]
    return {words[i]: int(words[i + 1]) for i in range(0, len(words), 2)}


def run_folder(out_root, exercise):
    latest = os.path.join(out_root, exercise, "latest")
    return os.path.realpath(latest) if os.path.islink(latest) else None


def csv_rows(folder):
    if folder is None or not os.path.exists(os.path.join(folder, "data.csv")):
        return None
    with open(os.path.join(folder, "data.csv")) as f:
        return [row for row in csv.reader(f)][1:]


def one(scenario, control_path, out_root, exercise, program):
    kind, at = scenario.split("@")
    at = int(at)
    out = os.path.join(out_root, f"{kind}{at}")
    cmd = program + ["--out", out]
    proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    pending, log, prompts, typed = "", "", 0, []
    while True:
        chunk = os.read(proc.stdout.fileno(), 4096).decode()
        if not chunk:
            raise SystemExit(f"{exercise} {scenario}: ended before prompt {at} (exit {proc.wait()}):\n{log}\n"
                             f"{proc.stderr.read().decode()}")
        log += chunk
        pending += chunk
        is_enter = pending.endswith(ENTER)
        number = NUMBER.search(pending)
        if not is_enter and not number:
            continue
        # The fixture actions the instructions before this prompt ask for (bar, inertia,
        # obstacle, push), in order.
        actions = sorted((m.start(), command(m)) for pattern, command in ACTIONS for m in pattern.finditer(pending))
        for _, command in actions:
            control(control_path, command)
        prompts += 1
        if prompts == at:
            break
        if is_enter:
            answer = "\n"
        else:
            ruler = RULER.search(pending)
            if ruler:
                angle = float(control(control_path, f"angle {ruler[1]}").split()[3])
                answer = f"{round(angle * ROD_LENGTH_M * 1000 / 0.5) * 0.5:.1f}\n"
            else:
                answer = TYPED_CM + "\n"
            typed.append(float(answer))
        proc.stdin.write(answer.encode())
        proc.stdin.flush()
        pending = ""
    # At the prompt: the program waits on the person. What it holds now must survive.
    time.sleep(0.3)  # a few keep-alive periods: the watchdog must not stop held motors
    folder = run_folder(out, exercise)
    rows_before = csv_rows(folder)
    before = modes(control_path)
    what = "Enter" if pending.endswith(ENTER) else "a number"
    if kind == "kill":
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        t0 = time.monotonic()
        while True:
            now = modes(control_path)
            elapsed = time.monotonic() - t0
            if all(v == 0 for v in now.values()):
                break
            if elapsed > 3.0:
                raise SystemExit(f"{exercise} {scenario}: modes {now} {elapsed:.2f} s after SIGKILL (watchdog "
                                 f"{WATCHDOG_S} s)")
            time.sleep(0.01)
        if elapsed > WATCHDOG_S + SIM_CYCLE_S + 0.1:
            raise SystemExit(f"{exercise} {scenario}: motors off only {elapsed:.3f} s after SIGKILL (watchdog "
                             f"{WATCHDOG_S} s + one cycle {SIM_CYCLE_S} s)")
        status = f"motors off {elapsed * 1e3:.0f} ms after SIGKILL"
    else:
        if kind == "int":
            proc.send_signal(signal.SIGINT)
        else:
            proc.stdin.close()
        rc = proc.wait(timeout=60)
        want_rc = 130 if kind == "int" else 1
        err = proc.stderr.read().decode()
        if rc != want_rc:
            raise SystemExit(f"{exercise} {scenario}: exit {rc}, expected {want_rc}:\n{log}\n{err}")
        now = modes(control_path)
        if any(v != 0 for v in now.values()):
            raise SystemExit(f"{exercise} {scenario}: modes {now} after the program ended")
        if folder is not None:
            s = json.load(open(os.path.join(folder, "summary.json")))
            p = s["provenance"]
            want = "interrupted" if kind == "int" else "failed"
            if p["status"] != want or s["status"] != want:
                raise SystemExit(f"{exercise} {scenario}: status {p['status']} / {s['status']}, expected {want}")
            reason = p.get("status_reason", "")
            want_reason = "Ctrl-C (SIGINT)" if kind == "int" else "end of input while asking for"
            if want_reason not in reason:
                raise SystemExit(f"{exercise} {scenario}: status_reason '{reason}' lacks '{want_reason}'")
            if exercise == "ex10_robot_speed" and typed:
                kept = s["results"].get("repetition_distances", {}).get("value")
                kept = kept if isinstance(kept, list) else [kept]
                if [round(v * 100, 9) for v in kept] != typed:
                    raise SystemExit(f"{exercise} {scenario}: summary.json keeps {kept} m of the typed {typed} cm")
        status = f"exit {rc}, status {'interrupted' if kind == 'int' else 'failed'}"
    rows_after = csv_rows(folder)
    if rows_before != rows_after:
        raise SystemExit(f"{exercise} {scenario}: data.csv had {rows_before} at the prompt, {rows_after} after")
    if exercise == "ex10_robot_speed" and typed:
        # Each typed distance is a row (run 3: the repetitions), summed along the tape.
        along = [float(r[3]) for r in rows_after if float(r[0]) == 3]
        expect = [sum(typed[:k + 1]) * 1e-2 for k in range(len(typed))]
        if len(along) != len(expect) or any(not math.isclose(a, e, rel_tol=1e-9) for a, e in zip(along, expect)):
            raise SystemExit(f"{exercise} {scenario}: repetition rows {along}, typed {typed} (cm)")
    motors_on = sum(1 for v in before.values() if v != 0)
    if os.environ.get("BENCH_FAULTS_VERBOSE"):
        print(f"  modes at the prompt: {before}")
    print(f"{exercise} {kind}@{at} (at a prompt for {what}, {motors_on} of {len(before)} motors on): "
          f"{0 if rows_after is None else len(rows_after)} rows kept, {status}")
    return motors_on


def main():
    control_path, out_root, exercise, scenarios = sys.argv[1:5]
    program = sys.argv[sys.argv.index("--") + 1:]
    on = [one(s, control_path, out_root, exercise, program) for s in scenarios.split(",")]
    # Each robot prompt holds the joints (position mode): a motor must have been on there
    # for the watchdog to be tested. (Not all six: on a loaded machine a module's watchdog
    # may have stopped its motor before the prompt - the safe side.)
    if exercise in ("ex10_robot_speed", "ex11_max_mass") and not all(on):
        raise SystemExit(f"{exercise}: a prompt had no motor on ({on}): the watchdog was not tested there")


if __name__ == "__main__":
    main()
