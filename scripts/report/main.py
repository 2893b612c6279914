#!/usr/bin/env python3
"""scripts/report.sh: the lab report of a results folder, its PDF, or a class overview.

  report.sh [RESULTS]                 RESULTS/report/index.html (default RESULTS: results/)
  report.sh --pdf [RESULTS]           ... and RESULTS/report/report.pdf (headless Chromium)
  report.sh --from bench [RESULTS]    show the newest bench run of each exercise
                                      (simulated: the simulated ones; default: the newest)
  report.sh --class DIR               DIR/index.html: one row per kit (every folder of DIR
                                      that holds exercise folders), each kit's own report too
  report.sh --photo FILE [RESULTS]    copy a photo of your robot into ex07_robot_design/photos/
  report.sh --video FILE [RESULTS]    copy a film of your robot into ex09_gait_control/videos/
                                      (both repeatable; then the report is made)
  report.sh --hand-in [RESULTS]       RESULTS/hand-in/report.pdf and code.zip (docs/handing-in.md);
                                      refuses while answers are missing, unless --allow-unanswered

Your answers live in RESULTS/answers.md, written with a heading per point on first use
and never overwritten.

Exit status: 0 written, 1 a file could not be read or written (or --hand-in with
unanswered points), 2 usage error.
"""
import argparse
import shutil
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from results_reader import ReportError, is_results_folder  # noqa: E402

PROG = "report.sh"
ROOT = Path(__file__).resolve().parent.parent.parent


class Usage(argparse.ArgumentParser):
    def error(self, message):
        print(f"{PROG}: {message} (see --help)", file=sys.stderr)
        sys.exit(2)


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    raise ReportError("no Chromium found for --pdf: scripts/install-deps.sh installs Debian's chromium")


def chromium_flags():
    # Headless, no GPU; as root Chromium needs --no-sandbox. Name resolution is mapped to
    # nothing, so no request can leave the machine.
    return ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--no-default-browser-check",
            "--host-resolver-rules=MAP * ~NOTFOUND", "--allow-file-access-from-files"]


def write_pdf(page, pdf):
    tmp = pdf.with_suffix(".pdf.tmp")
    command = [chromium(), *chromium_flags(), f"--print-to-pdf={tmp}", "--no-pdf-header-footer",
               "--virtual-time-budget=10000", page.resolve().as_uri()]
    done = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=300)
    if done.returncode != 0 or not tmp.is_file() or tmp.stat().st_size == 0:
        raise ReportError(f"Chromium could not print {page} to PDF (exit {done.returncode}): "
                          f"{done.stderr.strip().splitlines()[-1] if done.stderr.strip() else 'no message'}")
    tmp.replace(pdf)


def hand_in(results, page, context, args):
    import hand_in as hand_in_files
    a = context["answers"]
    if a["unanswered"] and not args.allow_unanswered:
        keys = ", ".join(k for k, _ in a["unanswered"])
        print(f"{PROG}: --hand-in: {len(a['unanswered'])} point(s) unanswered in {results / a['file']}: {keys} "
              f"(answer them, or --allow-unanswered)", file=sys.stderr)
        return 1
    if a["unanswered"]:
        print(f"{PROG}: warning: handing in with {len(a['unanswered'])} point(s) unanswered "
              f"(--allow-unanswered): {', '.join(k for k, _ in a['unanswered'])}", file=sys.stderr)
    if a["over_limit"]:
        over = ", ".join(f"{k} ({n} lines, at most {m})" for k, n, m in a["over_limit"])
        print(f"{PROG}: warning: answers over their line limit: {over}", file=sys.stderr)
    folder = results / "hand-in"
    folder.mkdir(parents=True, exist_ok=True)
    pdf = folder / "report.pdf"
    write_pdf(page, pdf)
    code, files, unresolved, names = hand_in_files.write_zip(results, results / a["file"], args.code)
    limit_mb = args.upload_limit_mb if args.upload_limit_mb is not None else hand_in_files.DEFAULT_UPLOAD_LIMIT_MB
    print(f"hand-in: {pdf} ({pdf.stat().st_size / 1e6:.1f} MB)")
    print(f"hand-in: {code} ({code.stat().st_size / 1e6:.2f} MB, {len(files) + 1} files: programs "
          f"{', '.join(names)}; list in MANIFEST.txt)")
    for name in unresolved:
        print(f"{PROG}: warning: the sources of {name} were not found: give them with --code DIR", file=sys.stderr)
    for f in (pdf, code):
        if f.stat().st_size > limit_mb * 1e6:
            print(f"{PROG}: warning: {f.name} is {f.stat().st_size / 1e6:.1f} MB, above the {limit_mb:g} MB assumed "
                  f"for a course's upload form (--upload-limit-mb sets yours; docs/handing-in.md)", file=sys.stderr)
    return 0


def main(argv):
    p = Usage(prog=PROG, description=__doc__.split("\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter,
              epilog="\n".join(__doc__.split("\n")[2:]))
    p.add_argument("results", nargs="?", default=None, help="results folder (results/)")
    p.add_argument("--pdf", action="store_true", help="also print the report to RESULTS/report/report.pdf")
    p.add_argument("--from", dest="source", choices=["newest", "bench", "simulated"], default="newest",
                   help="which run of each exercise to show (newest)")
    p.add_argument("--class", dest="class_dir", metavar="DIR", help="write the class overview of the kits in DIR")
    p.add_argument("--title", help="title of the page")
    p.add_argument("--photo", action="append", default=[], metavar="FILE", help="add a photo of your robot (ex07)")
    p.add_argument("--video", action="append", default=[], metavar="FILE", help="add a film of your robot (ex09)")
    p.add_argument("--hand-in", action="store_true", help="write RESULTS/hand-in/report.pdf and code.zip")
    p.add_argument("--allow-unanswered", action="store_true", help="--hand-in even with points unanswered")
    p.add_argument("--code", action="append", default=[], metavar="DIR",
                   help="--hand-in: the source folder of a program of yours (default: found from its runs)")
    p.add_argument("--upload-limit-mb", type=float, default=None, metavar="MB",
                   help="--hand-in: warn when a file is above this size (default: 10 MB, a common course limit)")
    args = p.parse_args(argv)
    if args.class_dir is not None and (args.photo or args.video or args.hand_in):
        p.error("--photo, --video and --hand-in work on one results folder, not with --class")
    if args.upload_limit_mb is not None and not args.upload_limit_mb > 0:
        p.error(f"--upload-limit-mb {args.upload_limit_mb:g}: must be a size above 0 MB")
    if not args.hand_in and (args.allow_unanswered or args.code or args.upload_limit_mb is not None):
        p.error("--allow-unanswered, --code and --upload-limit-mb go with --hand-in")

    try:
        if args.class_dir is not None:
            if args.results is not None:
                p.error("give either RESULTS or --class DIR, not both")
            import class_overview
            directory = Path(args.class_dir)
            if not directory.is_dir():
                p.error(f"--class: '{directory}' is not a folder")
            out, context = class_overview.write(directory, args.source, args.title)
            print(f"class overview: {out} ({len(context['kits'])} kits)")
            if args.pdf:
                write_pdf(out, out.with_name("class_overview.pdf"))
                print(f"pdf: {out.with_name('class_overview.pdf')}")
            return 0
        import lab_report
        results = Path(args.results) if args.results is not None else ROOT / "results"
        if not results.is_dir():
            p.error(f"results folder '{results}' does not exist")
        if not is_results_folder(results):
            p.error(f"'{results}' holds no exercise folder (exNN_name): run an exercise first")
        import own_media
        try:
            for kind, files in (("photos", args.photo), ("videos", args.video)):
                for f in files:
                    print(f"added: {own_media.add(results, kind, f)}")
        except own_media.UsageProblem as e:
            p.error(str(e))
        out, context = lab_report.write(results, args.source, args.title)
        c = context["counts"]
        a = context["answers"]
        print(f"report: {out} ({c['ok']} ok, {c['suspect']} suspect, {c['interrupted']} interrupted, "
              f"{c['missing']} not run)")
        print(f"answers: {results / a['file']}{' (written now: one heading per point)' if a['created'] else ''}: "
              f"{a['asked'] - len(a['unanswered'])} of {a['asked']} answered, {len(a['over_limit'])} over their limit")
        if args.pdf and not args.hand_in:
            pdf = out.with_name("report.pdf")
            write_pdf(out, pdf)
            print(f"pdf: {pdf}")
        if args.hand_in:
            return hand_in(results, out, context, args)
        return 0
    except ReportError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 1
    except ModuleNotFoundError as e:
        print(f"{PROG}: Python module '{e.name}' missing: scripts/install-deps.sh installs it", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
