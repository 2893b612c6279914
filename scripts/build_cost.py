#!/usr/bin/env python3
"""What the build costs, read from ninja's log: seconds per component and the slowest steps.

    python3 scripts/build_cost.py [BUILD_DIR] [--top N]

BUILD_DIR defaults to build/. Each step's time is its wall time from start to end as
ninja recorded it; a compile is one single-threaded process, so on an otherwise idle
machine the sum is the build's CPU seconds (beside other work it is an upper bound).
Only the newest run of each output counts: an incremental build replaces the times of
what it rebuilt, so the figures describe the tree as it was built last, in full.
"""
import argparse
import collections
import pathlib
import re
import sys

PROG = "build_cost.py"


def read_log(path):
    """{output: (start_ms, end_ms)}, the newest entry of each output."""
    try:
        lines = path.read_text().splitlines()
    except OSError as e:
        raise SystemExit(f"{PROG}: cannot read {path}: {e.strerror} (build first: scripts/build.sh)")
    if not lines or not lines[0].startswith("# ninja log v"):
        raise SystemExit(f"{PROG}: {path} is not a ninja log (first line {lines[0]!r} )" if lines
                         else f"{PROG}: {path} is empty")
    steps = {}
    for number, line in enumerate(lines[1:], start=2):
        fields = line.split("\t")
        if len(fields) < 4:
            raise SystemExit(f"{PROG}: {path}:{number}: expected start, end, mtime, output; got {line!r}")
        start_ms, end_ms, output = int(fields[0]), int(fields[1]), fields[3]
        steps[output] = (start_ms, end_ms)  # later lines are newer runs
    return steps


def component(output):
    """Which part of the project a build output belongs to."""
    m = re.match(r"libdofbox/CMakeFiles/dofbox_(\w+)\.dir/", output)
    if m:
        return m.group(1)
    m = re.match(r"libdofbox/libdofbox_(\w+)\.a$", output)
    if m:
        return m.group(1)
    for folder in ("tests", "exercises", "tools", "bench", "examples", "fuzz"):
        if output.startswith(folder + "/"):
            return folder
    if output.startswith("bin/"):
        return "linking programs"
    return "other"


def main(argv):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("build", nargs="?", default="build", help="the build folder (default: build)")
    parser.add_argument("--top", type=int, default=10, help="how many of the slowest steps to list (default 10)")
    args = parser.parse_args(argv)
    if args.top < 0:
        parser.error(f"--top {args.top} must not be negative")
    steps = read_log(pathlib.Path(args.build) / ".ninja_log")
    seconds = {out: (end - start) / 1000.0 for out, (start, end) in steps.items()}
    per_component = collections.defaultdict(lambda: [0.0, 0])
    for out, s in seconds.items():
        entry = per_component[component(out)]
        entry[0] += s
        entry[1] += 1
    total = sum(seconds.values())
    print(f"build steps of {args.build}: {len(seconds)} steps, {total:.0f} s summed")
    print(f"{'component':<20} {'seconds':>8} {'steps':>6} {'share':>6}")
    for name, (s, n) in sorted(per_component.items(), key=lambda kv: -kv[1][0]):
        print(f"{name:<20} {s:8.1f} {n:6d} {100 * s / total if total else 0:5.1f}%")
    print(f"\nthe {min(args.top, len(seconds))} slowest steps:")
    for out, s in sorted(seconds.items(), key=lambda kv: -kv[1])[:args.top]:
        print(f"{s:8.1f} s  {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
