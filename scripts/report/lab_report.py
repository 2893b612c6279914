"""The lab report of one results folder: RESULTS/report/index.html, one section per
exercise in the handout's order with the handout's discussion points as headings, the
figures and numbers each point asks for, the prediction beside the measurement, the
run's provenance, and a marked box for every suspect or interrupted result. Under each
point the student's answer from RESULTS/answers.md (answers.py; a visible empty box
until written), beside the renders the student's own photos and films (own_media.py),
and in exercise 9 the run of the student's own program when there is one."""
import os
import tomllib
from pathlib import Path

import answers as answers_file
import own_media
from results_reader import ReportError, newest_own_run, newest_run
from values import first_number, number_text, result_row, unit_text

ROOT = Path(__file__).resolve().parent.parent.parent
DISCUSSION_POINTS = ROOT / "data" / "report" / "discussion_points.toml"
TEMPLATES = Path(__file__).resolve().parent / "templates"
STYLES = Path(__file__).resolve().parent / "report.css"

VIDEO = (".mp4",)


def load_skeleton(path=DISCUSSION_POINTS):
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except OSError as e:
        raise ReportError(f"cannot read {path}: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        raise ReportError(f"{path}: {e}") from None
    exercises = data.get("exercise")
    if not isinstance(exercises, list) or not exercises:
        raise ReportError(f"{path}: no [[exercise]] tables")
    return exercises


def environment():
    import jinja2  # Debian python3-jinja2 (scripts/install-deps.sh)
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)),
                             autoescape=jinja2.select_autoescape(["html", "j2"]),
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    env.globals["styles"] = STYLES.read_text(encoding="utf-8")
    return env


def relative(path, start):
    return Path(os.path.relpath(path, start)).as_posix()


def media(path, page_dir, caption):
    kind = "video" if path.suffix.lower() in VIDEO + own_media.VIDEO_SUFFIXES else "image"
    found = own_media.poster(path, page_dir) if kind == "video" else None
    return {"src": relative(path, page_dir), "kind": kind, "name": path.name, "caption": caption,
            "poster": relative(found, page_dir) if found else None}


def describe_figure(exercise_title, name):
    """Alt text: what the figure shows, from its file name (the plot scripts' names say it)."""
    words = Path(name).stem.replace("_", " ")
    return f"{exercise_title}: {words}"


def other_run_value(results_root, key, run, source):
    """A value named "exNN_name:key" reads another exercise's run; a plain key this run's."""
    if ":" in key:
        exercise, key = key.split(":", 1)
        other = newest_run(results_root, exercise, source)
        if other is None:
            return None, f"{exercise} not run"
        found = other.result(key)
        return (found, f"{exercise}") if found else (None, f"{exercise} has no {key}")
    if run is None:
        return None, "not run"
    found = run.result(key)
    return (found, "") if found else (None, f"no {key}")


def comparison_rows(results_root, point, run, source):
    rows = []
    for c in point.get("compare", []):
        predicted, p_note = other_run_value(results_root, c["predicted"], run, source)
        measured, m_note = other_run_value(results_root, c["measured"], run, source)
        p_value = first_number(predicted[0]) if predicted else None
        m_value = first_number(measured[0]) if measured else None
        ratio = m_value / p_value if p_value not in (None, 0.0) and m_value is not None else None
        rows.append({
            "label": c["label"],
            "predicted": f"{number_text(p_value)} {unit_text(predicted[1])}".strip() if predicted else p_note,
            "measured": f"{number_text(m_value)} {unit_text(measured[1])}".strip() if measured else m_note,
            "ratio": number_text(ratio, 3) if ratio is not None else "n/a",
            "source": c["predicted"].split(":", 1)[0] if ":" in c["predicted"] else "this run",
        })
    return rows


def provenance_of(run):
    p = run.provenance
    inputs = [{"exercise": i.get("exercise", ""), "path": i.get("path", ""), "bench": i.get("bench", ""),
               "date": i.get("date", ""), "status": i.get("status", "")} for i in p.get("inputs", []) or []]
    return {"kind": run.kind, "bench": p.get("bench", ""), "date": p.get("date", ""),
            "seed": p.get("seed"), "version": p.get("version", ""), "run_status": p.get("status", ""),
            "command": " ".join(str(a) for a in p.get("command_line", []) or []), "inputs": inputs,
            "folder": str(run.folder), "program": run.program}


def shown_run(results_root, entry, source):
    """(run, note): a program of one's own's newest run when there is one, else the
    toolkit's; the note says which is shown and where the other is."""
    toolkit = newest_run(results_root, entry["folder"], source)
    own = newest_own_run(results_root, entry["folder"], source)
    if own is not None:
        other = f"; the toolkit's own {entry['folder']} run is in {toolkit.folder}" if toolkit else ""
        return own, {"own": True, "program": own.program or own.folder.name,
                     "text": f"Shown: the run of your program {own.program or own.folder.name}{other}."}
    if toolkit is not None and entry["folder"] == "ex09_gait_control":
        return toolkit, {"own": False, "program": "",
                         "text": f"Shown: the toolkit's own {entry['folder']}. A program of your own writes its run "
                                 f"to {entry['folder']}/programs/PROGRAM/ (dofbox/lab/gait_run_record.hpp) "
                                 f"and is shown here instead."}
    return toolkit, None


def own_media_of(results_root, page_dir, point):
    kind = point.get("own_media")
    if kind is None:
        return [], None
    found = [media(p, page_dir, f"Your {kind[:-1]}: {p.name}") for p in own_media.listed(results_root, kind)]
    return found, relative(own_media.folder_of(results_root, kind), results_root)


def section(results_root, page_dir, entry, source, answers):
    run, shown = shown_run(results_root, entry, source)
    used = set()
    points = []
    for index, point in enumerate(entry.get("point", [])):
        figures = []
        if run is not None:
            for name in point.get("figures", []):
                path = run.file(name)
                if path is not None:
                    used.add(path)
                    figures.append(media(path, page_dir, describe_figure(entry["title"], name)))
        missing_figures = [n for n in point.get("figures", []) if run is None or run.file(n) is None]
        rows, missing = [], []
        for key in point.get("results", []):
            row = result_row(run, key) if run is not None else None
            (rows if row else missing).append(row if row else key)
        key = answers_file.point_key(entry, index)
        own, own_folder = own_media_of(results_root, page_dir, point)
        points.append({"key": key, "text": point["text"], "figures": figures, "missing_figures": missing_figures,
                       "rows": rows, "missing_results": missing, "answer_lines": int(point.get("answer", 0)),
                       "answer": answers.by_point.get(key), "own_media": own, "own_folder": own_folder,
                       "own_kind": point.get("own_media"),
                       "compare": comparison_rows(results_root, point, run, source)})
    others, all_rows, checks = [], [], []
    if run is not None:
        others = [media(p, page_dir, describe_figure(entry["title"], p.name)) for p in run.figures() if p not in used]
        all_rows = [result_row(run, key) for key in sorted(run.summary.get("results", {}))]
        checks = [c for c in run.summary.get("checks", []) or [] if isinstance(c, dict)]
    anchor = entry["folder"].split("_", 1)[0]
    return {"anchor": anchor, "folder": entry["folder"], "title": entry["title"], "section": entry["section"],
            "weight_pct": entry.get("weight_pct"), "run": run is not None, "shown": shown,
            "status": run.status if run else "missing", "reasons": run.reasons if run else [],
            "provenance": provenance_of(run) if run else None, "points": points, "other_figures": others,
            "all_results": [r for r in all_rows if r], "checks": checks,
            "command": f"build/bin/{entry['folder']}"}


def build(results_root, source="newest", title=None, create_answers=True):
    """The context of the lab report of `results_root` (`create_answers`: write
    RESULTS/answers.md when it is missing)."""
    results_root = Path(results_root).resolve()
    page_dir = results_root / "report"
    exercises = load_skeleton()
    answers = answers_file.read(results_root, exercises, create_answers)
    sections = [section(results_root, page_dir, e, source, answers) for e in exercises]
    counts = {s: sum(1 for x in sections if x["status"] == s) for s in ("ok", "suspect", "interrupted", "missing")}
    asked = sum(1 for e in exercises for p in e.get("point", []) if int(p.get("answer", 0)))
    return {"title": title or "DOF BOX II practical: lab report", "results_root": str(results_root),
            "source": source, "sections": sections, "counts": counts,
            "answers": {"file": relative(answers.path, results_root), "created": answers.created, "asked": asked,
                        "unanswered": answers.unanswered, "over_limit": answers.over_limit,
                        "unknown": answers.unknown, "line_characters": answers_file.LINE_CHARACTERS},
            "answers_state": answers}


def write(results_root, source="newest", title=None, create_answers=True):
    """Writes RESULTS/report/index.html; returns its path."""
    results_root = Path(results_root).resolve()
    context = build(results_root, source, title, create_answers)
    html = environment().get_template("lab_report.html.j2").render(**context)
    out = results_root / "report" / "index.html"
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".html.tmp")
    tmp.write_text(html, encoding="utf-8")
    tmp.replace(out)
    return out, context
