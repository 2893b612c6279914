"""A scripted person at the bench, for the bench-mode tests: runs an exercise against
dofbox-sim's pseudo-terminal, reads its instructions as a student would, carries out
each fixture action on dofbox-sim's control channel (bar, inertia, obstacle, push),
reads the rod end's ruler from the true output angle (0.5 mm graduations), and
presses Enter. Usage: python3 scripted_operator.py CONTROL_SOCKET -- PROGRAM ARGS...
Exits with the program's exit code."""
import os
import re
import socket
import subprocess
import sys

ROD_LENGTH_M = 0.20  # module_load.hpp BarLoad::rod_length_m


def control(path, command):
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
        s.settimeout(5)
        s.connect(path)
        s.sendall((command + "\n").encode())
        reply = s.recv(300).decode().strip()
    if not reply.startswith("ok"):
        raise SystemExit(f"control '{command}' failed: {reply}")
    return reply


ACTIONS = [
    (re.compile(r"Module (0x[0-9A-Fa-f]+): slide the mass on the balanced bar to the ([0-9.]+) N m mark"),
     lambda m: f"bar {m[1]} {m[2]}"),
    (re.compile(r"Module (0x[0-9A-Fa-f]+): pin the ([0-9.]+) g m\^2 load"),
     lambda m: f"inertia {m[1]} {float(m[2]) / 1000}"),
    (re.compile(r"Module (0x[0-9A-Fa-f]+): place the obstacle under the bar at about (-?[0-9.]+) deg"),
     lambda m: f"obstacle {m[1]} {m[2]}"),
    (re.compile(r"Module (0x[0-9A-Fa-f]+): remove the obstacle"), lambda m: f"obstacle {m[1]} off"),
    (re.compile(r"Module (0x[0-9A-Fa-f]+): push the rod end gently (upwards|downwards) \S+ \(about ([0-9.]+) N\)"),
     lambda m: f"push {m[1]} {'' if m[2] == 'upwards' else '-'}{m[3]}"),
    (re.compile(r"Module (0x[0-9A-Fa-f]+): let go of the rod end"), lambda m: f"push {m[1]} 0"),
]
RULER = re.compile(r"Module (0x[0-9A-Fa-f]+): ruler reading at the rod end \[mm\]: ")
ENTER = "press Enter when done: "


def main():
    socket_path = sys.argv[1]
    program = sys.argv[sys.argv.index("--") + 1:]
    proc = subprocess.Popen(program, stdin=subprocess.PIPE, stdout=subprocess.PIPE)
    counts = {"actions": 0, "readings": 0, "enters": 0}
    pending = ""

    def answer(text):
        proc.stdin.write(text.encode())
        proc.stdin.flush()

    while True:
        chunk = os.read(proc.stdout.fileno(), 4096).decode()
        if not chunk:
            break
        sys.stdout.write(chunk)
        pending += chunk
        while True:
            found = []
            for pattern, command in ACTIONS:
                m = pattern.search(pending)
                if m:
                    found.append((m.start(), m.end(), lambda m=m, c=command: (control(socket_path, c(m)), "action")))
            m = RULER.search(pending)
            if m:
                def read_ruler(m=m):
                    reply = control(socket_path, f"angle {m[1]}")
                    angle_rad = float(reply.split()[3])
                    mm = round(angle_rad * ROD_LENGTH_M * 1000 / 0.5) * 0.5
                    answer(f"{mm:.1f}\n")
                    return None, "reading"
                found.append((m.start(), m.end(), read_ruler))
            cut = pending.find(ENTER)
            if cut >= 0:
                found.append((cut, cut + len(ENTER), lambda: (answer("\n"), "enter")))
            if not found:
                break
            start, end, act = min(found, key=lambda f: f[0])
            kind = act()[1]
            counts[{"action": "actions", "reading": "readings", "enter": "enters"}[kind]] += 1
            pending = pending[end:]
    rc = proc.wait(timeout=300)
    print(f"\nscripted operator: {counts['actions']} fixture actions, {counts['readings']} ruler readings, "
          f"{counts['enters']} Enter presses; exit {rc}")
    sys.exit(rc)


if __name__ == "__main__":
    main()
