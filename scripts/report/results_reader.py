"""Reading a results folder for the report: which run of each exercise to show, its
summary.json, its figures and its status.

A results folder (docs/results.md) holds, per exercise, the simulated run at the top
(`exNN_name/summary.json`) and bench runs under `exNN_name/runs/<UTC stamp>/` with
`latest` pointing at the newest. The report shows the newest run by its provenance date
(bench or simulated), unless asked for one kind (`--from bench|simulated`): the same
rule the exercises use for their upstream inputs.

A program of one's own doing an exercise (a student's ex09, dofbox/lab/gait_run_record.hpp)
writes under `exNN_name/programs/<program>/` by the same two rules; own_runs() finds them.
"""
import json
import re
from dataclasses import dataclass, field
from pathlib import Path

SUMMARY = "summary.json"


class ReportError(Exception):
    """A problem with the input that the user must fix (bad folder, unreadable file)."""


@dataclass
class Run:
    """One run of one exercise: its folder and what its summary.json says."""
    exercise: str
    folder: Path
    summary: dict
    kind: str  # "bench" or "simulated"

    @property
    def provenance(self):
        return self.summary.get("provenance", {})

    @property
    def program(self):
        """The program of one's own that made the run, or "" (the toolkit's exercise)."""
        return str(self.provenance.get("program", "") or "")

    @property
    def date(self):
        return self.provenance.get("date", "")

    @property
    def status(self):
        """ok, suspect or interrupted (older summaries without a status: from provenance)."""
        status = self.summary.get("status")
        if isinstance(status, str) and status in ("ok", "suspect", "interrupted"):
            return status
        return "interrupted" if self.provenance.get("status") == "interrupted" else "ok"

    @property
    def reasons(self):
        reasons = self.summary.get("suspect_reasons") or []
        if self.provenance.get("status") == "interrupted":
            reasons = ["the run was interrupted: it holds only what was measured before it stopped"] + list(reasons)
        return [str(r) for r in reasons]

    def result(self, key):
        """(value, unit) of a result key, or None when the run does not have it."""
        entry = self.summary.get("results", {}).get(key)
        if not isinstance(entry, dict) or "value" not in entry:
            return None
        return entry["value"], entry.get("unit", "")

    def file(self, name):
        """The path of a figure (figures/NAME) or a top-level file (NAME), if it exists."""
        for candidate in (self.folder / "figures" / name, self.folder / name):
            if candidate.is_file():
                return candidate
        return None

    def figures(self):
        """Every figure, photo and video of the run, sorted by name."""
        found = []
        figures = self.folder / "figures"
        if figures.is_dir():
            found += sorted(p for p in figures.iterdir() if p.suffix.lower() in (".png", ".svg", ".jpg", ".mp4"))
        found += sorted(p for p in self.folder.iterdir() if p.is_file() and p.suffix.lower() == ".mp4")
        return found


def load_summary(path):
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except OSError as e:
        raise ReportError(f"cannot read {path}: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise ReportError(f"{path} is not valid JSON (line {e.lineno}: {e.msg})") from None
    if not isinstance(summary, dict):
        raise ReportError(f"{path} is not a summary (expected a JSON object)")
    return summary


def runs_of(results_root, exercise, base=None):
    """Every run of `exercise` under `results_root`: the simulated one and the bench ones
    (`base`: another folder with the same layout, a program's own)."""
    base = Path(results_root) / exercise if base is None else Path(base)
    runs = []
    top = base / SUMMARY
    if top.is_file():
        summary = load_summary(top)
        kind = "simulated" if summary.get("provenance", {}).get("bench", "simulated") == "simulated" else "bench"
        runs.append(Run(exercise, base, summary, kind))
    bench_runs = base / "runs"
    if bench_runs.is_dir():
        for folder in sorted(bench_runs.iterdir()):
            if (folder / SUMMARY).is_file() and not folder.is_symlink():
                runs.append(Run(exercise, folder, load_summary(folder / SUMMARY), "bench"))
    return runs


def newest_run(results_root, exercise, source="newest"):
    """The run the report shows: the newest (by provenance date, then folder name), or
    the newest of one kind (source "bench" or "simulated"); None when there is none."""
    runs = runs_of(results_root, exercise)
    if source in ("bench", "simulated"):
        runs = [r for r in runs if r.kind == source]
    if not runs:
        return None
    return max(runs, key=lambda r: (r.date, str(r.folder)))


def own_runs(results_root, exercise):
    """Every run of a program of one's own doing `exercise` (exNN_name/programs/*/)."""
    programs = Path(results_root) / exercise / "programs"
    if not programs.is_dir():
        return []
    return [r for folder in sorted(programs.iterdir()) if folder.is_dir() for r in runs_of(results_root, exercise, folder)]


def newest_own_run(results_root, exercise, source="newest"):
    """The newest run of a program of one's own (of one kind with source), or None."""
    runs = own_runs(results_root, exercise)
    if source in ("bench", "simulated"):
        runs = [r for r in runs if r.kind == source]
    return max(runs, key=lambda r: (r.date, str(r.folder))) if runs else None


EXERCISE_NAME = re.compile(r"^ex\d\d_[a-z0-9_]+$")


def is_results_folder(path):
    """Whether `path` holds at least one exercise's folder."""
    path = Path(path)
    return path.is_dir() and any(EXERCISE_NAME.match(p.name) and p.is_dir() for p in path.iterdir())
