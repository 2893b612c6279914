#!/usr/bin/env bash
# ex01 in bench mode: the program talks to dofbox-sim over its pseudo-terminal (the
# path a student's program takes to /dev/ttyUSB0), and a scripted operator answers
# its prompts: each "slide the mass to X N m" instruction is carried out on
# dofbox-sim's control channel before Enter is pressed. The run must land as a bench
# run (runs/<timestamp>, latest) with plausible efficiency and friction.
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
# Twice real time keeps the wall-clock run short (~20 s) while the protocol's timing
# (settling after a reversal, sampling) still holds; pacing off for the same reason.
start_sim --speed 2 --no-pace --seed 4
py="$("$SRC/scripts/python_with_matplotlib.sh")"
"$py" - "$BIN/ex01_reducer_efficiency" "$tmp/bench" "$tmp/ctl" "$tmp/out" <<'PY' || fail "bench-mode run of ex01"
import json, os, re, socket, subprocess, sys
exe, port, control, out = sys.argv[1:]
proc = subprocess.Popen([exe, "--port", port, "--quick", "--out", out], stdin=subprocess.PIPE,
                        stdout=subprocess.PIPE, text=True)
def ctl(command):
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
        s.settimeout(5)
        s.connect(control)
        s.sendall((command + "\n").encode())
        reply = s.recv(200).decode()
    assert reply.startswith("ok"), f"control '{command}': {reply}"
mass = re.compile(r"Module (0x[0-9A-Fa-f]+): slide the mass .* to the ([0-9.]+) N m mark")
prompts = loads = 0
# The prompt "... press Enter when done: " ends without a newline: read raw chunks.
pending = ""
while True:
    chunk = os.read(proc.stdout.fileno(), 4096).decode()
    if not chunk:
        break
    print(chunk, end="")
    pending += chunk
    while True:
        m = mass.search(pending)
        cut = pending.find("press Enter when done:")
        if m and (cut < 0 or m.start() < cut):
            ctl(f"bar {m.group(1)} {m.group(2)}")
            loads += 1
            pending = pending[m.end():]
        elif cut >= 0:
            proc.stdin.write("\n"); proc.stdin.flush(); prompts += 1
            pending = pending[cut + len("press Enter when done:"):]
        else:
            break
rc = proc.wait(timeout=120)
assert rc == 0, f"ex01 exited {rc}"
assert loads >= 4 and prompts >= 4, f"{loads} loads, {prompts} prompts answered"
run = os.path.join(out, "ex01_reducer_efficiency", "latest")
assert os.path.islink(run), "bench run has no 'latest' link"
s = json.load(open(os.path.join(run, "summary.json")))
assert s["provenance"]["bench"] == port, s["provenance"]["bench"]
assert s["provenance"]["status"] == "complete"
r = {k: v["value"] for k, v in s["results"].items()}
assert not any(k.startswith("truth_") for k in r), "ground truth leaked into a bench run"
assert 0.5 < r["mesh_efficiency_lifting"] < 1.0, r["mesh_efficiency_lifting"]
assert 1e-4 < r["dynamic_friction_Nm"] < 2e-3, r["dynamic_friction_Nm"]
assert 1e-4 < r["static_friction_Nm"] < 2e-3, r["static_friction_Nm"]
print(f"bench mode: mesh efficiency {r['mesh_efficiency_lifting']:.3f}, friction {1e3 * r['dynamic_friction_Nm']:.3f} mN m")
PY
stop_sim
echo "ex01 bench mode through dofbox-sim: ok"
