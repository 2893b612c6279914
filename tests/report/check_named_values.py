#!/usr/bin/env python3
"""Every value a discussion point of the report names is one its exercise writes.

  check_named_values.py RESULTS

Reads the report's skeleton (data/report/discussion_points.toml: each point's `results`
and `compare` keys, "exNN_name:key" naming another exercise) and the summary.json of
each exercise's simulated run in RESULTS (a real regenerated kit); fails, listing every
key that no summary writes, so that a point never shows "no KEY" for a value renamed
in the program."""
import json
import sys
import tomllib
from pathlib import Path

SKELETON = Path(__file__).resolve().parent.parent.parent / "data" / "report" / "discussion_points.toml"


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    results = Path(argv[0])
    exercises = tomllib.loads(SKELETON.read_text(encoding="utf-8"))["exercise"]
    written, problems, named = {}, [], 0

    def keys_of(folder):
        if folder not in written:
            summary = results / folder / "summary.json"
            written[folder] = set(json.loads(summary.read_text())["results"]) if summary.is_file() else None
        return written[folder]

    for entry in exercises:
        for n, point in enumerate(entry.get("point", []), 1):
            names = list(point.get("results", []))
            for c in point.get("compare", []):
                names += [c["predicted"], c["measured"]]
            for name in names:
                folder, key = name.split(":", 1) if ":" in name else (entry["folder"], name)
                named += 1
                keys = keys_of(folder)
                if keys is None:
                    problems.append(f"{entry['folder']} point {n}: '{name}': {results / folder}/summary.json missing")
                elif key not in keys:
                    problems.append(f"{entry['folder']} point {n} names '{name}', which {folder}'s summary.json "
                                    f"does not write")
    for p in problems:
        print(f"check_named_values: {p}", file=sys.stderr)
    if problems:
        return 1
    print(f"check_named_values: all {named} named values are written by their exercises")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
