#!/usr/bin/env python3
"""Mutation smoke run: every planted regression of tests/mutation/mutants.toml must be
caught by the tests it names.

    scripts/mutation_smoke.sh [--work DIR] [--only NAME] [--jobs N] [--keep]

The tree as it is (tracked files, uncommitted edits included) is copied to DIR/src
(default: a new temporary folder; an earlier DIR is updated in place) and built into
DIR/src/build. The named tests
must pass there first; then each mutant in turn replaces its text, the test program is
rebuilt incrementally, its tests run, and the file is put back. A mutant is killed when
at least one test fails; the run fails (exit 1) when any mutant survives, and names the
tests that killed each one. A mutant whose text is not found exactly once, or that does
not compile, is an error of the mutant list (exit 2).
"""
import argparse
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

PROG = "mutation_smoke.sh"
ROOT = pathlib.Path(__file__).resolve().parent.parent


class ListError(Exception):
    """The mutant list itself is wrong (exit 2)."""


def load_mutants(path):
    try:
        data = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise ListError(f"{path}: {e}")
    mutants = data.get("mutant", [])
    for i, m in enumerate(mutants, start=1):
        for key in ("name", "why", "file", "find", "replace", "gtest"):
            if not isinstance(m.get(key), str) or not m[key]:
                raise ListError(f"{path}: mutant {i} ({m.get('name', '?')}): '{key}' missing or empty")
        if not isinstance(m.get("targets", []), list):
            raise ListError(f"{path}: mutant {i} ({m['name']}): 'targets' must be a list of build targets")
    return mutants


def copy_tree(dest):
    """The tracked files of the working tree, as they are now, into dest (changed ones only)."""
    files = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z"], check=True,
                           capture_output=True).stdout.decode().split("\0")
    for name in filter(None, files):
        src = ROOT / name
        if not src.is_file():
            continue  # deleted in the working tree
        target = dest / name
        data = src.read_bytes()
        if target.is_file() and target.read_bytes() == data:
            continue  # unchanged: its objects stay up to date
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(data)  # written now, so newer than any object built from the old text
        shutil.copymode(src, target)


def run(cmd, log, **kwargs):
    with open(log, "w") as f:
        return subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, **kwargs).returncode


def build(src, jobs, log, targets=("dofbox_tests",)):
    if not (src / "build" / "CMakeCache.txt").exists():
        generator = ["-G", "Ninja"] if shutil.which("ninja") else []
        if run(["cmake", "-S", str(src), "-B", str(src / "build"), *generator, "-DCMAKE_BUILD_TYPE=RelWithDebInfo",
                "-DDOFBOX_BUILD_BENCH=OFF"], log) != 0:
            return False
    return run(["cmake", "--build", str(src / "build"), "-j", str(jobs), "--target", *targets], log) == 0


def targets_of(mutants):
    """dofbox_tests and the programs the mutants' tests run (their `targets`)."""
    names = ["dofbox_tests"]
    for m in mutants:
        names += [t for t in m.get("targets", []) if t not in names]
    return names


def failed_tests(src, mutant, log):
    """Names of the mutant's tests that failed (empty: all passed)."""
    binary = src / "build" / "bin" / "dofbox_tests"
    with open(log, "w") as f:
        r = subprocess.run([str(binary), f"--gtest_filter={mutant['gtest']}"], cwd=src, stdout=f,
                           stderr=subprocess.STDOUT)
    text = pathlib.Path(log).read_text(errors="replace")
    if "0 tests from 0 test suites ran" in text:
        raise ListError(f"mutant '{mutant['name']}': --gtest_filter={mutant['gtest']} selects no test")
    failed = sorted(set(re.findall(r"^\[  FAILED  \] (\S+\.\S+)", text, re.M)))
    if r.returncode != 0 and not failed:
        failed = [f"dofbox_tests exit {r.returncode}"]
    if mutant.get("ctest"):
        ctest_log = str(log) + ".ctest"
        if run(["ctest", "--test-dir", str(src / "build"), "-R", mutant["ctest"], "--output-on-failure"], ctest_log) != 0:
            failed += [m for m in re.findall(r"\d+ - (\S+) \(Failed\)", pathlib.Path(ctest_log).read_text())] or ["ctest"]
    return failed


def main(argv):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("--work", type=pathlib.Path, help="scratch folder (default: a new temporary one)")
    parser.add_argument("--only", action="append", default=[], metavar="NAME", help="run only this mutant (repeatable)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2, help="build parallelism")
    parser.add_argument("--keep", action="store_true", help="keep the scratch folder")
    parser.add_argument("--list", type=pathlib.Path, default=ROOT / "tests" / "mutation" / "mutants.toml",
                        help="the mutant list (default: tests/mutation/mutants.toml)")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error(f"--jobs {args.jobs} must be at least 1")
    try:
        mutants = load_mutants(args.list)
        names = {m["name"] for m in mutants}
        for n in args.only:
            if n not in names:
                raise ListError(f"--only '{n}': no such mutant in {args.list} (have: {', '.join(sorted(names))})")
        if args.only:
            mutants = [m for m in mutants if m["name"] in args.only]
        work = args.work or pathlib.Path(tempfile.mkdtemp(prefix="dofbox-mutants-"))
        src = work / "src"
        logs = work / "logs"
        logs.mkdir(parents=True, exist_ok=True)
        print(f"{PROG}: {len(mutants)} mutants; scratch tree {src}")
        copy_tree(src)  # over an earlier scratch tree: only changed files are rewritten
        t0 = time.monotonic()
        targets = targets_of(mutants)
        if not build(src, args.jobs, logs / "build-baseline.log", targets):
            raise ListError(f"the unmutated copy does not build: {logs / 'build-baseline.log'}")
        for m in mutants:
            before = failed_tests(src, m, logs / f"baseline-{m['name'].replace(' ', '_')}.log")
            if before:
                raise ListError(f"mutant '{m['name']}': its tests fail without the mutation: {', '.join(before)}")
        print(f"baseline built and every mutant's tests pass unmutated ({time.monotonic() - t0:.0f} s)")

        survivors = []
        for m in mutants:
            path = src / m["file"]
            original = path.read_text()
            if original.count(m["find"]) != 1:
                raise ListError(f"mutant '{m['name']}': {m['file']} holds its text {original.count(m['find'])} times, "
                                f"not once: {m['find']!r}")
            slug = m["name"].replace(" ", "_")
            t = time.monotonic()
            try:
                path.write_text(original.replace(m["find"], m["replace"]))
                if not build(src, args.jobs, logs / f"build-{slug}.log", targets_of([m])):
                    raise ListError(f"mutant '{m['name']}' does not compile: {logs / f'build-{slug}.log'}")
                killed_by = failed_tests(src, m, logs / f"tests-{slug}.log")
            finally:
                path.write_text(original)
                os.utime(path)  # newer than the mutant's objects: the next build recompiles it
            seconds = time.monotonic() - t
            if killed_by:
                shown = ", ".join(killed_by[:4]) + (f" and {len(killed_by) - 4} more" if len(killed_by) > 4 else "")
                print(f"killed    {m['name']:<26} {seconds:5.0f} s  by {shown}")
            else:
                print(f"SURVIVED  {m['name']:<26} {seconds:5.0f} s  ({m['why']}; tests {m['gtest']})")
                survivors.append(m["name"])
        build(src, args.jobs, logs / "build-restored.log", targets)
        print(f"{len(mutants) - len(survivors)} of {len(mutants)} mutants killed in {time.monotonic() - t0:.0f} s")
        if not args.keep and args.work is None:
            shutil.rmtree(work)
        if survivors:
            print(f"{PROG}: {len(survivors)} mutant(s) survived: {', '.join(survivors)}", file=sys.stderr)
            return 1
        return 0
    except ListError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
