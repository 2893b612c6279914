#!/usr/bin/env bash
# dofbox-sim's control channel serves every client on its own: one client that connects
# and says nothing and one that sends without reading its replies (dropped once 64 kB of
# replies wait for it) hold up no other - a third gets every reply within 100 ms - and
# 100 clients at once each get their answers. A line longer than 4 kB is refused, not
# echoed back, and does not grow the simulator; numbers are parsed strictly (hex floats
# refused, underflow named).
set -euo pipefail
source "$(dirname "$0")/sim_helpers.bash" "$1" "$2"
start_sim
py="$("$SRC/scripts/python_with_matplotlib.sh")"
"$py" - "$tmp/ctl" "$sim_pid" <<'PY' || fail "control channel clients"
import socket, sys, threading, time
path, pid = sys.argv[1], sys.argv[2]

def connect():
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.settimeout(5)
    s.connect(path)
    return s

def ask(s, line):
    s.sendall((line + "\n").encode())
    reply = b""
    while not reply.endswith(b"\n"):
        chunk = s.recv(65536)
        assert chunk, f"connection closed waiting for the reply to {line[:40]!r}"
        reply += chunk
    return reply.decode()

def rss_kB():
    for line in open(f"/proc/{pid}/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1])

silent = connect()                      # connects and sends nothing, ever
flooder = connect()                     # sends and never reads
flooder.settimeout(None)
dropped = threading.Event()
def flood():
    try:
        while True:
            flooder.sendall(b"time\n" * 2000)
    except OSError:
        dropped.set()
threading.Thread(target=flood, daemon=True).start()
time.sleep(0.2)
third = connect()
worst = 0.0
for k in range(100):
    t0 = time.monotonic()
    reply = ask(third, "time")
    worst = max(worst, time.monotonic() - t0)
    assert reply.startswith("ok time"), reply
assert worst < 0.1, f"a reply took {worst * 1e3:.0f} ms beside a silent and a non-reading client"
assert dropped.wait(10), "the client that never reads was not dropped"
print(f"beside a silent and a non-reading client (dropped): 100 replies, slowest {worst * 1e3:.1f} ms")

# 100 clients in parallel, 5 commands each.
answers, errors = [], []
def client(n):
    try:
        s = connect()
        got = [ask(s, cmd) for cmd in ("time", "modules", f"angle 0x1{n % 6}", "time", "help")]
        s.close()
        answers.append(all(g.startswith("ok") for g in got) and len(got) == 5)
    except Exception as e:  # noqa: BLE001 - reported below
        errors.append(repr(e))
threads = [threading.Thread(target=client, args=(n,)) for n in range(100)]
t0 = time.monotonic()
for t in threads: t.start()
for t in threads: t.join()
assert not errors, errors[:3]
assert len(answers) == 100 and all(answers), f"{answers.count(True)} of 100 clients got their 5 answers"
print(f"100 parallel clients: every one got its 5 answers in {time.monotonic() - t0:.2f} s")

# A 20 MB line: refused in one short reply, not echoed; the simulator does not grow.
before = rss_kB()
big = connect()
big.sendall(b"inertia 0x10 " + b"9" * 20_000_000 + b"\n")
reply = big.recv(65536).decode()
assert reply.startswith("error: command line longer than 4096 bytes refused"), reply[:200]
assert len(reply) < 200, f"{len(reply)} bytes of reply"
assert ask(big, "time").startswith("ok time"), "the client was not served after its long line"
grown = rss_kB() - before
assert grown < 4000, f"the simulator grew by {grown} kB"
print(f"a 20 MB line: refused ({reply.strip()}), RSS grew {grown} kB")

# Numbers: one strict parser.
s = connect()
for cmd, want in (("push 0x10 0x1p3", "hexadecimal"), ("push 0x10 1e-400", "underflow"),
                  ("push 0x10 1e400", "overflow"), ("push 0x10 nan", "not finite"), ("push 0x10 2.5", "ok push")):
    r = ask(s, cmd)
    assert want in r, f"{cmd}: {r}"
print("numbers: hex floats refused, underflow and overflow named")
silent.close()
PY
stop_sim
echo "dofbox-sim control clients: ok"
