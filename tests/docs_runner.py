#!/usr/bin/python3
"""Runs the shell blocks of README.md and docs/*.md that are marked runnable, and checks
the key lines of their output, so that a documented command cannot drift from the code.

The marker (README.md, "Documentation"): an HTML comment right before a fenced block,

    <!-- runnable -->            or  <!-- runnable exit=1 -->
    ```sh
    build/bin/dofbox registers | head -3
    ```
    <!-- expect: position_setpoint -->

Each `expect:` comment after the block names a text the block's output (stdout and
stderr) must contain. A block runs with bash -euo pipefail in a fresh folder that looks
like the repository root (build/bin -> the built programs; data, docs, scripts,
examples -> the sources), so `build/bin/...` and `data/...` work as written; results
land in that folder and go with it.

usage: docs_runner.py BIN_DIR SOURCE_DIR [--list]
"""
import os
import re
import subprocess
import sys
import tempfile

MARK = re.compile(r"^<!--\s*runnable(?:\s+exit=(\d+))?\s*-->\s*$")
EXPECT = re.compile(r"^<!--\s*expect:\s*(.*?)\s*-->\s*$")
FENCE = re.compile(r"^```(\w*)\s*$")
BLOCK_TIMEOUT_S = 180


def blocks_of(path):
    """(line, exit code, script, [expected texts]) of each marked block of a file."""
    lines = open(path, encoding="utf-8").read().split("\n")
    out = []
    i = 0
    while i < len(lines):
        m = MARK.match(lines[i])
        if not m:
            i += 1
            continue
        start = i + 1
        if start >= len(lines) or not FENCE.match(lines[start]) or FENCE.match(lines[start]).group(1) not in ("sh", "bash"):
            raise SystemExit(f"{path}:{i + 1}: a runnable marker must be followed by a ```sh block")
        end = start + 1
        while end < len(lines) and lines[end].strip() != "```":
            end += 1
        if end >= len(lines):
            raise SystemExit(f"{path}:{start + 1}: the block is not closed")
        script = "\n".join(lines[start + 1:end])
        expected = []
        j = end + 1
        while j < len(lines) and EXPECT.match(lines[j]):
            expected.append(EXPECT.match(lines[j]).group(1))
            j += 1
        out.append((start + 1, int(m.group(1) or 0), script, expected))
        i = j
    return out


def documents(source):
    docs = [os.path.join(source, "README.md")]
    folder = os.path.join(source, "docs")
    docs += sorted(os.path.join(folder, f) for f in os.listdir(folder) if f.endswith(".md"))
    return docs


def run_block(bin_dir, source, script):
    with tempfile.TemporaryDirectory(prefix="docs-block-") as root:
        os.makedirs(os.path.join(root, "build"))
        os.symlink(bin_dir, os.path.join(root, "build", "bin"))
        for name in ("data", "docs", "scripts", "examples"):
            os.symlink(os.path.join(source, name), os.path.join(root, name))
        env = dict(os.environ)
        env["PATH"] = bin_dir + os.pathsep + env.get("PATH", "")
        p = subprocess.run(["bash", "-euo", "pipefail", "-c", script], cwd=root, env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, timeout=BLOCK_TIMEOUT_S, text=True, errors="replace")
        return p.returncode, p.stdout


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip().split("\n")[-1], file=sys.stderr)
        return 2
    bin_dir, source = os.path.abspath(argv[0]), os.path.abspath(argv[1])
    failures = 0
    total = 0
    for doc in documents(source):
        name = os.path.relpath(doc, source)
        for line, want_exit, script, expected in blocks_of(doc):
            total += 1
            if "--list" in argv:
                print(f"{name}:{line}: {script.splitlines()[0] if script else ''}")
                continue
            code, output = run_block(bin_dir, source, script)
            missing = [e for e in expected if e not in output]
            if code != want_exit or missing:
                failures += 1
                print(f"FAIL {name}:{line}: exit {code} (expected {want_exit}); missing: {missing}\n"
                      f"--- script:\n{script}\n--- output:\n{output}", file=sys.stderr)
            else:
                print(f"ok   {name}:{line} ({len(expected)} expected lines)")
    if total == 0:
        print("no runnable block found: the marker is <!-- runnable --> before a ```sh block", file=sys.stderr)
        return 1
    print(f"{total - failures} of {total} runnable blocks pass")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
