#!/usr/bin/env python3
"""The scheduler behind scripts/regenerate.sh (see its --help): regenerates the result
folders of the simulated bench for one or more kits, exercises running concurrently.

Every exercise program in --bin (exNN_name) runs once per kit with the kit's seed
(seed + 100 (k - 1)) into the kit's folder (--out itself for one kit, --out/kit-NN for
several). Within a kit only the results chain is ordered: ex04 after ex01, ex05 after
ex01 and ex04 (it reads ex01's efficiency), ex06 after ex05 (it reads ex05's gains);
the other exercises (ex02, ex03, ex07 ... ex11) depend on nothing and run beside them.
Each exercise is one process with its own simulated bench and clock, so what it writes
does not depend on what runs beside it (tests/cli/regenerate_parallel.sh checks
--jobs 2 against --jobs 1). --jobs N exercise processes run at a time, longest chains
first. A figure is drawn as soon as its exercise is done, by scripts/plot_server.py
(matplotlib imported once, each plot in a forked child at nice +5).

Progress goes to stdout: on a terminal one refreshed line (kits done / total, the
running exercises, an estimate of the time left), otherwise one line per finished
exercise. At the end a table gives ok / suspect / failed / skipped per kit and exercise
("suspect": the result's summary.json has "status": "suspect"; a missing field is ok;
"skipped": an exercise whose input, earlier in the chain, failed or is incomplete;
"interrupted": the program ended but its summary.json says "status": "interrupted" - part
of the data and no results, plotted and marked as such, counted as a failure). ex04, ex05
and ex06 are given "--from simulated", so that they read the run this regeneration wrote,
never a stale one nor a bench run of the same folder; --only NN reruns exercise NN and
everything that reads its results (--only 01: ex01, ex04, ex05, ex06). Each kit's statuses
are also written to KIT/logs/regenerate.tsv, from which --table rebuilds the table
(after kits were run elsewhere from --print-jobs' lines).

Exit status: 0 all ok or suspect, 1 something failed, 2 usage error, 130 interrupted.
"""
import argparse
import json
import os
import shlex
import shutil
import signal
import selectors
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PROG = "regenerate.sh"

# Wall seconds of each exercise on the project's shared 2-core machine (full protocol;
# --quick takes about half). Only the first estimate of the time left uses them: it is
# rescaled by the run's own times as exercises finish.
# They also order the launches (the longest chain first), so the robot runs, which
# take longest since the Coulomb contacts and the straight gait, start at once.
# Measured: scripts/bench_lab.sh, 2026-12-16 17:41 (ex10's back and forth walked back
# from the forwards run).
ESTIMATE_S = {"01": 1.8, "02": 0.2, "03": 1.8, "04": 0.5, "05": 0.2, "06": 0.2, "07": 4.5, "08": 2.0,
              "09": 1.8, "10": 12.5, "11": 14.0}
# The results chain of the handout: exercise -> the exercises whose results it reads
# (or may read) from the same kit folder.
DEPENDS = {"04": ["01"], "05": ["01", "04"], "06": ["05"]}
# The exercises that read an earlier result get "--from simulated": the simulated run
# this regeneration has just written, never a stale one nor a newer bench run of the
# same folder (exercises run by a student pick the newest run, bench or simulated).
READS_UPSTREAM = {"04", "05", "06"}
# What ex09 walks when it makes its video (scripts/lab.sh's default, --video-of 09): one
# gait period each way and a stop between, ~9 s simulated, instead of the 26 s default
# demonstration: its video costs about 0.6 CPU s per simulated second (bench/README.md),
# and lab.sh stays a 20-second command.
VIDEO_RUN = {"09": ["--run", "forward:1,stop:0.5,backward:1"]}
# Its time then (the video is most of it), so that it starts among the first.
VIDEO_ESTIMATE_S = {"09": 8.0}


class Usage(argparse.ArgumentParser):
    def error(self, message):
        print(f"{PROG}: {message} (see --help)", file=sys.stderr)
        sys.exit(2)


def usage_error(message):
    print(f"{PROG}: {message}", file=sys.stderr)
    sys.exit(2)


def parse_arguments(argv):
    p = Usage(prog=PROG, allow_abbrev=False,
              description="Regenerates the simulated bench's result folders of one or more kits.",
              epilog="Examples: regenerate.sh --kits 12 --seed 1000 --out results/kits | "
                     "regenerate.sh --kits 40 --out /srv/kits --print-jobs --jobs 1 | parallel")
    p.add_argument("--bin", default=str(ROOT / "build" / "bin"), help="the built exercise programs (%(default)s)")
    p.add_argument("--out", default=str(ROOT / "results"),
                   help="results folder (%(default)s); with several kits OUT/kit-01 ... OUT/kit-NN")
    p.add_argument("--kits", default="1", help="number of kits, one seed each (1)")
    p.add_argument("--seed", default="1", help="seed of kit 1; kit k has SEED + 100 (k - 1) (1)")
    p.add_argument("--jobs", default=None, help=f"exercise processes at a time (the number of cores: {os.cpu_count()})")
    p.add_argument("--quick", action="store_true", help="fewer points per exercise (tests)")
    p.add_argument("--only", default=None, metavar="NN[,NN...]",
                   help="regenerate only these exercises (e.g. 01 or ex01,ex03) and every exercise that reads "
                        "their results (ex01 -> ex04, ex05, ex06)")
    p.add_argument("--no-plots", action="store_true", help="do not draw the figures")
    p.add_argument("--video", action="store_true", help="ex08-ex11 also write video.mp4 (about 1 s of wall time per simulated second; bench/README.md)")
    p.add_argument("--video-of", default="", metavar="NN[,NN...]",
                   help="only these of ex08-ex11 write video.mp4 (e.g. 09: scripts/lab.sh's default)")
    p.add_argument("--print-jobs", action="store_true",
                   help="print one self-contained command per kit (for GNU parallel or a job array) and exit")
    p.add_argument("--table", action="store_true",
                   help="print the table of the kits already regenerated in OUT (from KIT/logs/regenerate.tsv) and exit")
    a = p.parse_args(argv)
    if not a.kits.isdigit() or int(a.kits) < 1:
        usage_error(f"--kits '{a.kits}' must be a positive integer")
    if not a.seed.isdigit():
        usage_error(f"--seed '{a.seed}' must be a non-negative integer")
    if a.jobs is not None and (not a.jobs.isdigit() or int(a.jobs) < 1):
        usage_error(f"--jobs '{a.jobs}' must be a positive integer")
    if a.print_jobs and a.table:
        usage_error("--print-jobs and --table exclude each other")
    if a.only is not None:
        numbers = set()
        for item in a.only.split(","):
            item = item.strip().lower()
            number = item[2:4] if item.startswith("ex") else item
            if not (len(number) == 2 and number.isdigit()) or (item.startswith("ex") and len(item) > 4
                                                                 and item[4] != "_"):
                usage_error(f"--only '{a.only}': '{item}' is not an exercise number (01 .. 11, or ex01)")
            numbers.add(number)
        a.only = with_dependents(numbers)
    video_of, a.video_of = a.video_of, set()
    for item in filter(None, (i.strip().lower() for i in video_of.split(","))):
        number = item[2:4] if item.startswith("ex") else item
        if number not in ("08", "09", "10", "11"):
            usage_error(f"--video-of '{item}': only ex08 .. ex11 make a video (08, 09, 10, 11)")
        a.video_of.add(number)
    a.jobs_given = a.jobs is not None
    a.kits, a.seed = int(a.kits), int(a.seed)
    a.jobs = int(a.jobs) if a.jobs is not None else (os.cpu_count() or 1)
    a.bin, a.out = os.path.abspath(a.bin), os.path.abspath(a.out)
    return a


def with_dependents(numbers):
    """`numbers` and every exercise that reads their results, transitively."""
    out = set(numbers)
    changed = True
    while changed:
        changed = False
        for n, deps in DEPENDS.items():
            if n not in out and any(d in out for d in deps):
                out.add(n)
                changed = True
    return out


def kit_folders(args):
    """[(kit number, seed, folder)] of every kit."""
    out = []
    for k in range(1, args.kits + 1):
        folder = args.out if args.kits == 1 else os.path.join(args.out, f"kit-{k:02d}")
        out.append((k, args.seed + 100 * (k - 1), folder))
    return out


def print_jobs(args):
    for k, seed, folder in kit_folders(args):
        cmd = [str(ROOT / "scripts" / "regenerate.sh"), "--bin", args.bin, "--out", folder, "--seed", str(seed)]
        if args.quick:
            cmd.append("--quick")
        if args.no_plots:
            cmd.append("--no-plots")
        if args.video:
            cmd.append("--video")
        elif args.video_of:
            cmd += ["--video-of", ",".join(sorted(args.video_of))]
        if args.only:
            cmd += ["--only", ",".join(sorted(args.only))]
        if args.jobs_given:
            cmd += ["--jobs", str(args.jobs)]
        print(shlex.join(cmd))


def find_exercises(bin_dir):
    found = []
    for path in sorted(Path(bin_dir).glob("ex[0-9][0-9]_*")):
        if path.is_file() and os.access(path, os.X_OK):
            found.append(path)
    return found


def result_status(folder):
    """The result's top-level "status" in summary.json: 'suspect', 'incomplete' (the
    program ended but its result says "interrupted": part of the data, no results) or
    'ok' (also for a summary without the field)."""
    try:
        with open(os.path.join(folder, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        return "ok"
    status = summary.get("status") if isinstance(summary, dict) else None
    if isinstance(status, dict):
        status = status.get("value", status.get("status"))
    if isinstance(status, str) and status.lower() == "interrupted":
        return "incomplete"
    return "suspect" if isinstance(status, str) and status.lower() == "suspect" else "ok"


def seconds_text(s):
    s = max(0, int(round(s)))
    return f"{s} s" if s < 60 else f"{s // 60} min {s % 60:02d} s"


class Task:
    def __init__(self, kit, seed, folder, exe):
        self.kit, self.seed, self.folder, self.exe = kit, seed, folder, exe
        self.name = exe.name
        self.number = self.name[2:4]
        self.deps = []         # Tasks of the same kit
        self.dependents = []
        self.state = "waiting"  # waiting, running, ok, suspect, failed, skipped, interrupted
        self.proc = None
        self.start = self.end = None
        self.rc = None
        self.plot = ""         # "", queued, running, ok, failed
        self.chain_s = 0.0     # estimated time to the end of its chain (priority)

    @property
    def log(self):
        return os.path.join(self.folder, "logs", f"{self.name}.log")

    @property
    def plot_log(self):
        return os.path.join(self.folder, "logs", f"plot_ex{self.number}.log")

    def finished(self):
        return self.state not in ("waiting", "running")


class Regeneration:
    def __init__(self, args, exercises):
        self.args = args
        self.tasks = []
        self.kits = kit_folders(args)
        for k, seed, folder in self.kits:
            by_number = {}
            for exe in exercises:
                t = Task(k, seed, folder, exe)
                by_number[t.number] = t
                self.tasks.append(t)
            for t in by_number.values():
                t.deps = [by_number[d] for d in DEPENDS.get(t.number, []) if d in by_number]
                for d in t.deps:
                    d.dependents.append(t)
        factor = 0.5 if args.quick else 1.0
        self.base_estimate = {t.number: factor * (VIDEO_ESTIMATE_S[t.number] if t.number in args.video_of and
                                                  t.number in VIDEO_ESTIMATE_S else ESTIMATE_S.get(t.number, 2.0))
                              for t in self.tasks}
        for t in reversed(self.tasks):  # chains: dependents come later in exercise order
            t.chain_s = self.base_estimate[t.number] + max((d.chain_s for d in t.dependents), default=0.0)
        self.tty = sys.stdout.isatty()
        self.start = time.monotonic()
        self.interrupted = False
        self.plot_server = None
        self.plot_queue = []
        self.plots_running = {}
        self.plot_failures = []
        self.last_refresh = 0.0
        self.selector = None
        self.plot_server_open = False
        self.plot_server_dead = False

    # -- estimates -------------------------------------------------------------------
    def estimate(self, number):
        done = [t for t in self.tasks if t.state in ("ok", "suspect", "failed") and t.end is not None]
        same = [t.end - t.start for t in done if t.number == number]
        if same:
            return sum(same) / len(same)
        base = sum(self.base_estimate[t.number] for t in done)
        ratio = (sum(t.end - t.start for t in done) / base) if base > 0 else 1.0
        return self.base_estimate[number] * ratio

    def time_left(self):
        now = time.monotonic()
        waiting = sum(self.estimate(t.number) for t in self.tasks if t.state == "waiting")
        running = [max(0.0, self.estimate(t.number) - (now - t.start)) for t in self.tasks if t.state == "running"]
        return max((waiting + sum(running)) / self.args.jobs, max(running, default=0.0))

    # -- progress --------------------------------------------------------------------
    def kits_done(self):
        done = 0
        for k, _, _ in self.kits:
            mine = [t for t in self.tasks if t.kit == k]
            if all(t.finished() for t in mine) and all(t.plot in ("", "ok", "failed") for t in mine):
                done += 1
        return done

    def status_text(self):
        now = time.monotonic()
        finished = sum(1 for t in self.tasks if t.finished())
        running = [t for t in self.tasks if t.state == "running"]
        names = " ".join(
            (f"{t.kit:02d}:" if len(self.kits) > 1 else "") + f"ex{t.number} {now - t.start:.0f}s" for t in running)
        plots = len(self.plots_running) + len(self.plot_queue)
        text = (f"kits {self.kits_done()}/{len(self.kits)} done, exercises {finished}/{len(self.tasks)}"
                f" | running: {names or '-'}" + (f" | plots {plots}" if plots else "")
                + f" | ~{seconds_text(self.time_left())} left")
        return text

    def refresh(self, force=False):
        if not self.tty:
            return
        now = time.monotonic()
        if not force and now - self.last_refresh < 0.5:
            return
        self.last_refresh = now
        width = shutil.get_terminal_size((100, 20)).columns
        sys.stdout.write("\r\033[K" + self.status_text()[: max(10, width - 1)])
        sys.stdout.flush()

    def say(self, line):
        if self.tty:
            sys.stdout.write("\r\033[K")
        print(line, flush=True)
        self.refresh(force=True)

    def report_finished(self, t):
        label = f"kit {t.kit:02d} " if len(self.kits) > 1 else ""
        state = t.state if t.state != "failed" else f"FAILED (exit {t.rc}, see {t.log})"
        if t.state == "incomplete":
            state = "interrupted (its summary.json: part of the data, no results)"
        seconds = f"{t.end - t.start:6.1f} s" if t.end is not None and t.start is not None else "       -"
        if self.tty:
            if t.state not in ("ok",):
                self.say(f"{label}{t.name:<26} {seconds}  {state}")
            else:
                self.refresh(force=True)
        else:
            print(f"{label}{t.name:<26} {seconds}  {state:<8} | {self.status_text()}", flush=True)

    # -- plots -----------------------------------------------------------------------
    def start_plot_server(self):
        finder = ROOT / "scripts" / "python_with_matplotlib.sh"
        found = subprocess.run(["bash", str(finder)], stdout=subprocess.PIPE, text=True)
        if found.returncode != 0:
            print(f"{PROG}: figures need matplotlib (see above), or pass --no-plots", file=sys.stderr)
            sys.exit(1)
        python = found.stdout.strip()
        self.plot_server = subprocess.Popen(
            [python, str(ROOT / "scripts" / "plot_server.py")], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
        os.set_blocking(self.plot_server.stdout.fileno(), False)
        self.plot_buffer = ""

    def queue_plot(self, t):
        script = ROOT / "scripts" / f"plot_ex{t.number}.py"
        if self.plot_server is None or not script.is_file():
            return
        if self.plot_server_dead:
            t.plot = "failed"
            self.plot_failures.append(t)
            return
        t.plot = "queued"
        self.plot_queue.append(t)
        self.feed_plots()

    def feed_plots(self):
        while self.plot_queue and len(self.plots_running) < self.args.jobs:
            t = self.plot_queue.pop(0)
            rid = str(id(t))
            self.plots_running[rid] = t
            t.plot = "running"
            script = ROOT / "scripts" / f"plot_ex{t.number}.py"
            request = f"{rid}\t{script}\t{os.path.join(t.folder, t.name)}\t{t.plot_log}\n"
            try:
                self.plot_server.stdin.write(request.encode())
                self.plot_server.stdin.flush()
            except BrokenPipeError:
                self.plot_server_died()

    def plot_server_died(self):
        for t in list(self.plots_running.values()) + self.plot_queue:
            t.plot = "failed"
            self.plot_failures.append(t)
            self.kit_maybe_done(t.kit)
        self.plots_running.clear()
        self.plot_queue.clear()
        if self.selector is not None and self.plot_server_open:
            self.selector.unregister(self.plot_server.stdout)
        self.plot_server_open = False
        self.plot_server_dead = True

    def read_plot_replies(self):
        try:
            chunk = os.read(self.plot_server.stdout.fileno(), 65536).decode()
        except BlockingIOError:
            return
        if not chunk:
            self.say(f"{PROG}: the plot server ended early (figures not drawn)")
            self.plot_server_died()
            return
        self.plot_buffer += chunk
        while "\n" in self.plot_buffer:
            line, self.plot_buffer = self.plot_buffer.split("\n", 1)
            rid, _, rc = line.partition("\t")
            t = self.plots_running.pop(rid, None)
            if t is None:
                continue
            t.plot = "ok" if rc == "0" else "failed"
            if t.plot == "failed":
                self.plot_failures.append(t)
                self.say(f"{'kit %02d ' % t.kit if len(self.kits) > 1 else ''}plot_ex{t.number}.py FAILED "
                         f"(see {t.plot_log})")
            self.kit_maybe_done(t.kit)
        self.feed_plots()

    # -- exercises -------------------------------------------------------------------
    def launch(self, t):
        os.makedirs(os.path.join(t.folder, "logs"), exist_ok=True)
        cmd = [str(t.exe), "--yes", "--seed", str(t.seed), "--out", t.folder] + (["--quick"] if self.args.quick else [])
        if t.number in READS_UPSTREAM:
            cmd += ["--from", "simulated"]
        if t.number in ("08", "09", "10", "11") and not (self.args.video or t.number in self.args.video_of):
            cmd.append("--no-video")  # the video costs ~1 s per simulated second (issue 11)
        elif t.number in self.args.video_of:
            cmd += VIDEO_RUN.get(t.number, [])
        t.start = time.monotonic()
        with open(t.log, "wb") as log, open(os.devnull, "rb") as devnull:
            try:
                t.proc = subprocess.Popen(cmd, stdin=devnull, stdout=log, stderr=subprocess.STDOUT)
            except OSError as e:  # e.g. the program is being relinked
                log.write(f"{PROG}: cannot start {t.exe}: {e.strerror}\n".encode())
                t.end, t.rc, t.state = time.monotonic(), 127, "failed"
                self.report_finished(t)
                self.skip(t)
                self.kit_maybe_done(t.kit)
                return False
        t.state = "running"
        return True

    def skip(self, t):
        for d in t.dependents:
            if d.state == "waiting":
                d.state = "skipped"
                self.report_finished(d)
                self.skip(d)

    def reap(self):
        for t in self.tasks:
            if t.state != "running":
                continue
            rc = t.proc.poll()
            if rc is None:
                continue
            t.end = time.monotonic()
            t.rc = rc
            if rc == 0:
                t.state = result_status(os.path.join(t.folder, t.name))
                if not self.interrupted:
                    self.queue_plot(t)  # an incomplete result is plotted too, marked as such
                if t.state == "incomplete":
                    self.skip(t)  # its dependents would read a result without results
            else:
                t.state = "interrupted" if self.interrupted else "failed"
                self.skip(t)
            self.report_finished(t)
            self.kit_maybe_done(t.kit)

    def kit_maybe_done(self, kit):
        mine = [t for t in self.tasks if t.kit == kit]
        if not all(t.finished() for t in mine) or any(t.plot in ("queued", "running") for t in mine):
            return
        if getattr(self, "_kit_reported", None) is None:
            self._kit_reported = set()
        if kit in self._kit_reported:
            return
        self._kit_reported.add(kit)
        write_kit_tsv(mine)
        if len(self.kits) > 1:
            counts = {}
            for t in mine:
                counts[t.state] = counts.get(t.state, 0) + 1
            text = ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
            self.say(f"== kit {kit:02d} done ({self.kits_done()}/{len(self.kits)}): {text} -> {mine[0].folder}")

    def ready(self):
        return [t for t in self.tasks if t.state == "waiting" and all(d.state in ("ok", "suspect") for d in t.deps)]

    def run(self):
        sel = self.selector = selectors.DefaultSelector()
        wake_r, wake_w = os.pipe()
        os.set_blocking(wake_r, False)
        os.set_blocking(wake_w, False)
        signal.set_wakeup_fd(wake_w, warn_on_full_buffer=False)
        signal.signal(signal.SIGCHLD, lambda *_: None)

        def interrupt(signum, _frame):
            if not self.interrupted:
                self.interrupted = True
                if signum != signal.SIGINT:  # a terminal's Ctrl-C reaches the exercises itself
                    for t in self.tasks:
                        if t.state == "running":
                            t.proc.send_signal(signal.SIGINT)

        signal.signal(signal.SIGINT, interrupt)
        signal.signal(signal.SIGTERM, interrupt)
        sel.register(wake_r, selectors.EVENT_READ, "wake")
        if not self.args.no_plots:
            self.start_plot_server()
            sel.register(self.plot_server.stdout, selectors.EVENT_READ, "plots")
            self.plot_server_open = True
        if not self.tty:
            print(f"regenerating {len(self.kits)} kit(s) x {len(self.tasks) // len(self.kits)} exercises, "
                  f"{self.args.jobs} at a time -> {self.args.out}", flush=True)
        while True:
            if not self.interrupted:
                running = sum(1 for t in self.tasks if t.state == "running")
                for t in sorted(self.ready(), key=lambda t: (t.kit, -t.chain_s, t.number)):
                    if running >= self.args.jobs:
                        break
                    if self.launch(t):
                        running += 1
            else:
                for t in self.tasks:
                    if t.state == "waiting":
                        t.state = "interrupted"
            self.refresh(force=True)
            exercises_left = any(t.state == "running" for t in self.tasks) or (
                not self.interrupted and any(t.state == "waiting" for t in self.tasks))
            if not exercises_left and not self.plots_running and not self.plot_queue:
                break
            for key, _ in sel.select(timeout=0.5):
                if key.data == "wake":
                    try:
                        while os.read(wake_r, 512):
                            pass
                    except BlockingIOError:
                        pass
                elif key.data == "plots":
                    self.read_plot_replies()
            self.reap()
        if self.plot_server is not None:
            try:
                self.plot_server.stdin.close()
            except BrokenPipeError:
                pass
            self.plot_server.wait()
        signal.set_wakeup_fd(-1)
        for k, _, _ in self.kits:
            self.kit_maybe_done(k)
        if self.tty:
            sys.stdout.write("\r\033[K")
        print(f"regenerated {len(self.kits)} kit(s) in {time.monotonic() - self.start:.1f} s"
              f" ({self.args.jobs} at a time)")
        rows = [(k, seed, folder, {t.number: (t.state, t.plot) for t in self.tasks if t.kit == k})
                for k, seed, folder in self.kits]
        failed = print_table(rows, self.args.out)
        if self.interrupted:
            return 130
        return 1 if failed else 0


def write_kit_tsv(tasks):
    path = os.path.join(tasks[0].folder, "logs", "regenerate.tsv")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path + ".tmp", "w") as f:
        f.write("exercise\tstatus\tseconds\tplot\tseed\n")
        for t in tasks:
            seconds = f"{t.end - t.start:.2f}" if t.end is not None and t.start is not None else ""
            f.write(f"{t.name}\t{t.state}\t{seconds}\t{t.plot or '-'}\t{t.seed}\n")
    os.replace(path + ".tmp", path)


def print_table(rows, out):
    """rows: [(kit, seed, folder, {number: (state, plot)})]. Returns True if anything failed."""
    numbers = sorted({n for _, _, _, cells in rows for n in cells})
    shown = {"ok": "ok", "suspect": "suspect", "failed": "FAILED", "skipped": "skipped",
             "incomplete": "interrupted", "interrupted": "stopped", "waiting": "-", "not run": "-"}
    header = ["kit", "seed"] + [f"ex{n}" for n in numbers]
    lines = []
    counts = {}
    failed = False
    plot_failed = []
    for kit, seed, folder, cells in rows:
        line = [f"{kit:02d}", str(seed)]
        for n in numbers:
            state, plot = cells.get(n, ("not run", ""))
            counts[state] = counts.get(state, 0) + 1
            text = shown.get(state, state)
            if plot == "failed":
                text += "*"
                plot_failed.append(f"kit {kit:02d} plot_ex{n}.py ({os.path.join(folder, 'logs', f'plot_ex{n}.log')})")
            if state not in ("ok", "suspect") or plot == "failed":
                failed = True
            line.append(text)
        lines.append(line)
    widths = [max(len(r[i]) for r in [header] + lines) for i in range(len(header))]
    print("  ".join(h.ljust(w) for h, w in zip(header, widths)).rstrip())
    for line in lines:
        print("  ".join(c.ljust(w) for c, w in zip(line, widths)).rstrip())
    named = {"interrupted": "stopped", "incomplete": "interrupted (result without results)"}
    print("total: " + ", ".join(f"{counts[s]} {named.get(s, s)}" for s in
                                ["ok", "suspect", "incomplete", "failed", "skipped", "interrupted", "not run"]
                                if counts.get(s)))
    if plot_failed:
        print("* the figure failed: " + "; ".join(plot_failed))
    print(f"results: {out} (logs in each kit's logs/)")
    return failed


def table_from_files(args):
    rows = []
    numbers = set()
    for k, seed, folder in kit_folders(args):
        cells = {}
        path = os.path.join(folder, "logs", "regenerate.tsv")
        try:
            with open(path) as f:
                next(f)
                for line in f:
                    name, state, _seconds, plot, *_ = line.rstrip("\n").split("\t")
                    if state in ("ok", "suspect", "incomplete"):
                        state = result_status(os.path.join(folder, name))
                    cells[name[2:4]] = (state, "" if plot == "-" else plot)
                    numbers.add(name[2:4])
        except (OSError, StopIteration, ValueError):
            pass
        rows.append((k, seed, folder, cells))
    for _, _, _, cells in rows:
        for n in numbers:
            cells.setdefault(n, ("not run", ""))
    return 1 if print_table(rows, args.out) else 0


def main(argv):
    args = parse_arguments(argv)
    if args.print_jobs:
        print_jobs(args)
        return 0
    if args.table:
        return table_from_files(args)
    exercises = find_exercises(args.bin)
    if args.only:
        exercises = [e for e in exercises if e.name[2:4] in args.only]
    if not exercises:
        print(f"{PROG}: no exercise programs in {args.bin}: build first (scripts/build.sh)", file=sys.stderr)
        return 1
    return Regeneration(args, exercises).run()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
