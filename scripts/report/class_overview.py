"""The class overview for teaching assistants: DIR/index.html with one row per kit (every
folder under DIR that holds exercise folders, e.g. regenerate.sh's kit-01 ... kit-NN),
one column per key result (data/report/class_columns.toml), the spread across kits
(mean, n-1 standard deviation, min-max) with a small strip plot per column, and every
suspect, interrupted, failed or missing cell marked in words and linked to the kit's
own report (written beside it, KIT/report/index.html)."""
import csv
import math
import os
import statistics
import tomllib
from pathlib import Path

import lab_report
from results_reader import ReportError, is_results_folder, newest_run
from values import first_number, number_text

COLUMNS = lab_report.ROOT / "data" / "report" / "class_columns.toml"


def load_columns(path=COLUMNS):
    try:
        with open(path, "rb") as f:
            columns = tomllib.load(f).get("column", [])
    except OSError as e:
        raise ReportError(f"cannot read {path}: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        raise ReportError(f"{path}: {e}") from None
    for i, c in enumerate(columns):
        for field in ("label", "exercise", "key"):
            if not isinstance(c.get(field), str):
                raise ReportError(f"{path}: column {i + 1} has no '{field}'")
    return columns


def kit_folders(directory):
    kits = sorted(p for p in Path(directory).iterdir() if p.is_dir() and is_results_folder(p))
    if not kits and is_results_folder(directory):
        kits = [Path(directory)]
    if not kits:
        raise ReportError(f"'{directory}' holds no kit folder (a folder with exNN_name folders inside)")
    return kits


def regenerate_states(kit):
    """exercise number -> state from regenerate.sh's KIT/logs/regenerate.tsv (failed, skipped...)."""
    states = {}
    log = kit / "logs" / "regenerate.tsv"
    if log.is_file():
        with open(log, encoding="utf-8") as f:
            for row in csv.reader(f, delimiter="\t"):
                if len(row) >= 2 and row[0].startswith("ex"):
                    states[row[0][2:4]] = row[1]
    return states


def cell(kit, column, page_dir, source, states):
    number = column["exercise"][2:4]
    run = newest_run(kit, column["exercise"], source)
    link = Path(os.path.relpath(kit / "report" / "index.html", page_dir)).as_posix() + "#ex" + number
    state = states.get(number)
    if run is None:
        status = "failed" if state == "failed" else "skipped" if state == "skipped" else "missing"
        return {"status": status, "text": {"failed": "✗ failed", "skipped": "skipped"}.get(status, "not run"),
                "value": None, "link": link, "title": f"{column['exercise']}: {status}"}
    found = run.result(column["key"])
    value = None
    if found is not None:
        raw = found[0]
        if isinstance(raw, list):
            item = int(column.get("item", 0))
            raw = raw[item] if item < len(raw) else None
        value = first_number(raw)
        if value is not None:
            value *= float(column.get("scale", 1.0))
    status = "failed" if state == "failed" else run.status
    text = number_text(value, 3) if value is not None else "n/a"
    if status != "ok":
        text = {"suspect": "⚠ ", "interrupted": "⚠ ", "failed": "✗ "}.get(status, "") + text
    reasons = "; ".join(run.reasons)
    return {"status": status, "text": text, "value": value if status == "ok" else value, "link": link,
            "title": f"{column['exercise']} {column['key']}: {status}" + (f": {reasons}" if reasons else "")}


def spread(values):
    values = [v for v in values if v is not None and math.isfinite(v)]
    if not values:
        return {"n": 0, "mean": "n/a", "sd": "n/a", "range": "n/a", "values": []}
    sd = statistics.stdev(values) if len(values) > 1 else float("nan")
    return {"n": len(values), "mean": number_text(statistics.fmean(values), 3),
            "sd": number_text(sd, 2) if math.isfinite(sd) else "n/a (one kit)",
            "range": f"{number_text(min(values), 3)} – {number_text(max(values), 3)}", "values": values}


def strip_plot(values, width=150, height=26):
    """An inline SVG strip plot: one tick per kit on the column's range, the mean as a bar."""
    if not values:
        return ""
    lo, hi = min(values), max(values)
    span = hi - lo if hi > lo else 1.0
    x = lambda v: 6 + (width - 12) * ((v - lo) / span if hi > lo else 0.5)  # noqa: E731
    ticks = "".join(f'<line x1="{x(v):.1f}" y1="6" x2="{x(v):.1f}" y2="20" stroke="#333" stroke-width="1.5"/>'
                    for v in values)
    mean = statistics.fmean(values)
    return (f'<svg class="strip" width="{width}" height="{height}" viewBox="0 0 {width} {height}" role="img" '
            f'aria-label="{len(values)} kits from {number_text(lo, 3)} to {number_text(hi, 3)}, mean {number_text(mean, 3)}">'
            f'<line x1="6" y1="13" x2="{width - 6}" y2="13" stroke="#bbb"/>{ticks}'
            f'<rect x="{x(mean) - 2:.1f}" y="2" width="4" height="22" fill="none" stroke="#000" stroke-width="1.5"/></svg>')


def build(directory, source="newest", title=None):
    directory = Path(directory).resolve()
    columns = load_columns()
    kits = []
    for kit in kit_folders(directory):
        lab_report.write(kit, source, create_answers=False)  # a kit's folder is its students'
        states = regenerate_states(kit)
        cells = [cell(kit, c, directory, source, states) for c in columns]
        kits.append({"name": kit.name if kit != directory else kit.name, "report":
                     Path(os.path.relpath(kit / "report" / "index.html", directory)).as_posix(),
                     "cells": cells, "flagged": sum(1 for c in cells if c["status"] != "ok")})
    spreads = []
    for i, _ in enumerate(columns):
        ok_values = [k["cells"][i]["value"] for k in kits if k["cells"][i]["status"] == "ok"]
        s = spread(ok_values)
        s["plot"] = strip_plot(s["values"])
        spreads.append(s)
    counts = {}
    for k in kits:
        for c in k["cells"]:
            counts[c["status"]] = counts.get(c["status"], 0) + 1
    return {"title": title or "DOF BOX II practical: class overview", "directory": str(directory),
            "columns": columns, "kits": kits, "spreads": spreads, "counts": counts, "source": source}


def write(directory, source="newest", title=None):
    directory = Path(directory).resolve()
    context = build(directory, source, title)
    html = lab_report.environment().get_template("class_overview.html.j2").render(**context)
    out = directory / "index.html"
    tmp = out.with_suffix(".html.tmp")
    tmp.write_text(html, encoding="utf-8")
    tmp.replace(out)
    return out, context
