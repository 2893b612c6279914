"""The student's answers: RESULTS/answers.md, written by report.sh on first use with one
heading per exercise and per discussion point (the handout's words and the point's
line limit) and never overwritten; read back, each answer is rendered as Markdown under
its point (Debian's python3-markdown), and the report counts the unanswered points and
the answers over their limit.

A point's heading starts "## N.K" (exercise N, its K-th point): the number ties an
answer to its point, the words after it are only for the reader. A line is what the PDF
prints on one line, LINE_CHARACTERS characters; blank lines do not count."""
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from results_reader import ReportError

FILE_NAME = "answers.md"
LINE_CHARACTERS = 100
POINT_HEADING = re.compile(r"^## (\d+)\.(\d+)\b.*$", re.M)
EXERCISE_HEADING = re.compile(r"^# .*$", re.M)
COMMENT = re.compile(r"<!--.*?-->", re.S)

PREAMBLE = f"""# Your answers: DOF BOX II practical

<!-- Made by scripts/report.sh on first use; it never overwrites this file. Write each
answer under its point in Markdown (paragraphs, lists, **bold**, `code`, tables). Keep
the point headings ("## 1.2 ...") as they are: the number ties your answer to its
point. A line is what the PDF prints on one line, about {LINE_CHARACTERS} characters; the
report counts the points still unanswered and the answers over their limit.
Then: scripts/report.sh --hand-in RESULTS (docs/handing-in.md). -->
"""


def exercise_number(entry):
    return int(entry["folder"][2:4])


def point_key(entry, index):
    """'9.1': exercise 9, its first discussion point."""
    return f"{exercise_number(entry)}.{index + 1}"


def limit_text(lines):
    return f"at most {lines} line{'s' if lines != 1 else ''}" if lines else "optional: no text asked"


def skeleton(exercises):
    parts = [PREAMBLE]
    for entry in exercises:
        parts.append(f"\n# {entry['title']}\n")
        for i, point in enumerate(entry.get("point", [])):
            lines = int(point.get("answer", 0))
            # The limit in the heading, unless the handout's words already give it.
            said = lines and re.search(rf"\b{lines} lines\b", point["text"])
            suffix = "" if said else f" ({limit_text(lines)})"
            parts.append(f"\n## {point_key(entry, i)} {point['text']}{suffix}\n\n")
    return "".join(parts)


def ensure(results_root, exercises):
    """RESULTS/answers.md: written when missing (returns True), never overwritten."""
    path = Path(results_root) / FILE_NAME
    if path.exists():
        return path, False
    try:
        with open(path, "x", encoding="utf-8") as f:  # "x": never replaces a file made meanwhile
            f.write(skeleton(exercises))
    except FileExistsError:
        return path, False
    except OSError as e:
        raise ReportError(f"cannot write {path}: {e.strerror}") from None
    return path, True


def printed_lines(text):
    return sum(max(1, math.ceil(len(line.rstrip()) / LINE_CHARACTERS)) for line in text.splitlines() if line.strip())


def parse(text):
    """{'9.1': answer text} of every point heading in `text` (comments removed)."""
    answers = {}
    matches = list(POINT_HEADING.finditer(text))
    for n, m in enumerate(matches):
        end = matches[n + 1].start() if n + 1 < len(matches) else len(text)
        following = EXERCISE_HEADING.search(text, m.end(), end)
        body = text[m.end():following.start() if following else end]
        key = f"{int(m.group(1))}.{int(m.group(2))}"
        answers[key] = COMMENT.sub("", body).strip()
    return answers


def render(markdown_text):
    import markdown  # Debian python3-markdown (scripts/install-deps.sh)
    return markdown.markdown(markdown_text, extensions=["extra", "sane_lists"], output_format="html")


@dataclass
class Answers:
    path: Path
    created: bool
    by_point: dict = field(default_factory=dict)     # key -> {"html", "lines", "limit", "over"}
    unanswered: list = field(default_factory=list)   # [(key, point text)]
    over_limit: list = field(default_factory=list)   # [(key, lines, limit)]
    unknown: list = field(default_factory=list)      # headings that match no point


def read(results_root, exercises, create=True):
    """The answers of RESULTS/answers.md; `create`: write the file first when missing
    (a class overview reads the kits' answers without writing into their folders)."""
    if create:
        path, created = ensure(results_root, exercises)
    else:
        path, created = Path(results_root) / FILE_NAME, False
        if not path.is_file():
            result = Answers(path, False)
            result.unanswered = [(point_key(e, i), p["text"]) for e in exercises
                                 for i, p in enumerate(e.get("point", [])) if int(p.get("answer", 0))]
            return result
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise ReportError(f"cannot read {path}: {e.strerror}") from None
    except UnicodeDecodeError as e:
        raise ReportError(f"{path} is not UTF-8 text (byte {e.start}): save it as UTF-8") from None
    written = parse(text)
    result = Answers(path, created)
    known = set()
    for entry in exercises:
        for i, point in enumerate(entry.get("point", [])):
            key = point_key(entry, i)
            known.add(key)
            limit = int(point.get("answer", 0))
            body = written.get(key, "")
            if not body:
                if limit:
                    result.unanswered.append((key, point["text"]))
                continue
            lines = printed_lines(body)
            over = bool(limit) and lines > limit
            if over:
                result.over_limit.append((key, lines, limit))
            result.by_point[key] = {"html": render(body), "lines": lines, "limit": limit, "over": over}
    result.unknown = sorted(k for k in written if k not in known)
    return result
