"""report.sh --hand-in RESULTS: what the handout asks to hand in ("your pdf report and a
zip file ... containing all of your robot's programming codes"), in RESULTS/hand-in/:

  report.pdf   the lab report (answers, figures, photos; each video as its first frame)
  code.zip     code/<program>/   the sources and build file of each program of one's own
                                 whose runs are in RESULTS (found from their provenance:
                                 the build folder's CMakeCache.txt names the sources), or
                                 of --code DIR
               robot/            the robot design and gait files the runs used (their
                                 summary.json parameters and command lines)
               answers.md
               MANIFEST.txt      every file of the zip with its size
  No build outputs, results or videos go into the zip: the videos are graded from the
  report's folder (docs/handing-in.md)."""
import json
import shlex
import zipfile
from pathlib import Path

from results_reader import ReportError, own_runs, runs_of

ROOT = Path(__file__).resolve().parent.parent.parent
# Course upload forms are small; this is the limit assumed (a common Moodle setting).
DEFAULT_UPLOAD_LIMIT_MB = 10
SOURCE_SUFFIXES = {".c", ".cc", ".cpp", ".cxx", ".h", ".hh", ".hpp", ".hxx", ".ipp", ".cmake", ".toml", ".md", ".txt",
                   ".py", ".m", ".sh"}
BUILD_FILES = {"CMakeLists.txt", "Makefile", "makefile", "meson.build", "CMakePresets.json"}
NEVER = {".git", "results", "hand-in", "__pycache__", ".cache"}
ROBOT_EXERCISES = ("ex07_robot_design", "ex08_joint_trajectory", "ex09_gait_control", "ex10_robot_speed",
                   "ex11_max_mass")


def is_build_folder(folder):
    return (folder / "CMakeCache.txt").is_file() or folder.name.startswith(("build", "cmake-build"))


def source_files(folder):
    """The program's sources and build files under `folder`: no build folder, results,
    videos or other outputs."""
    found = []
    for path in sorted(folder.rglob("*")):
        relative = path.relative_to(folder)
        parents = [folder.joinpath(*relative.parts[:i]) for i in range(1, len(relative.parts))]
        if any(p.name in NEVER or p.name.startswith(".") or is_build_folder(p) for p in parents):
            continue
        if path.is_file() and (path.name in BUILD_FILES or path.suffix.lower() in SOURCE_SUFFIXES):
            found.append(path)
    return found


def cache_value(cache, key):
    for line in cache.read_text(encoding="utf-8", errors="replace").splitlines():
        if line.startswith(key + ":"):
            return line.split("=", 1)[1] if "=" in line else None
    return None


def program_sources(executable, program):
    """The source folder of `program` built as `executable`: the nearest CMakeCache.txt
    above it names `<program>_SOURCE_DIR` (project(<program>)), else its home folder."""
    folder = Path(executable).resolve().parent
    for candidate in [folder, *folder.parents]:
        cache = candidate / "CMakeCache.txt"
        if cache.is_file():
            for key in (f"{program}_SOURCE_DIR", "CMAKE_HOME_DIRECTORY"):
                value = cache_value(cache, key)
                if value and Path(value).is_dir() and (Path(value) / "CMakeLists.txt").is_file():
                    if key == "CMAKE_HOME_DIRECTORY" and Path(value).resolve() == ROOT:
                        return None  # the toolkit itself is not the student's code
                    return Path(value)
            return None
    return None


def option_value(command_line, option):
    for i, arg in enumerate(command_line):
        if arg == option and i + 1 < len(command_line):
            return command_line[i + 1]
        if arg.startswith(option + "="):
            return arg.split("=", 1)[1]
    return None


def shipped_or_path(value, kind):
    """A file named by a run: a path, or a name of the shipped data (data/robots/NAME.toml)."""
    if value is None:
        return None
    path = Path(value)
    if path.suffix == ".toml" or "/" in value:
        return path if path.is_file() else None
    shipped = ROOT / "data" / kind / f"{value}.toml"
    return shipped if shipped.is_file() else None


def design_files(results_root):
    """The robot design and gait files the robot runs used, from their provenance."""
    found = {}
    runs = [r for e in ROBOT_EXERCISES for r in runs_of(results_root, e) + own_runs(results_root, e)]
    for run in runs:
        parameters = run.summary.get("parameters", {}) or {}
        command = [str(a) for a in run.provenance.get("command_line", []) or []]
        robot = shipped_or_path(parameters.get("robot") or option_value(command, "--robot"), "robots")
        gait = (shipped_or_path(parameters.get("gait_file"), "gaits") or
                shipped_or_path(option_value(command, "--gait"), "gaits") or
                shipped_or_path(parameters.get("gait") if isinstance(parameters.get("gait"), str) else None, "gaits"))
        for f in (robot, gait):
            if f is not None:
                found[f.resolve()] = f"robot/{f.name}" if f is robot else f"robot/gaits/{f.name}"
    return found


def programs(results_root, code_dirs):
    """{program name: source folder}: of each own run (newest first), and --code DIRs."""
    out = {}
    for d in code_dirs:
        d = Path(d)
        if not d.is_dir():
            raise ReportError(f"--code '{d}': no such folder")
        out[d.resolve().name] = d.resolve()
    unresolved = []
    for exercise in ROBOT_EXERCISES:
        for run in sorted(own_runs(results_root, exercise), key=lambda r: r.date, reverse=True):
            name = run.program or run.folder.name
            if name in out:
                continue
            command = run.provenance.get("command_line") or []
            executable = (run.summary.get("parameters", {}) or {}).get("executable") or (command[0] if command else None)
            source = program_sources(executable, name) if executable else None
            if source is None:
                unresolved.append(f"{name} (run {run.folder})")
            else:
                out[name] = source
    return out, unresolved


def write_zip(results_root, answers_path, code_dirs):
    """RESULTS/hand-in/code.zip; returns (path, [(name in zip, size)], notes)."""
    results_root = Path(results_root)
    found, unresolved = programs(results_root, code_dirs)
    if not found:
        raise ReportError("no program of your own found: its runs in RESULTS/ex09_gait_control/programs/ name the "
                          "program, or give its source folder with --code DIR" +
                          (f" (sources not found for {', '.join(unresolved)})" if unresolved else ""))
    entries = []  # (name in zip, file on disk)
    for name, folder in found.items():
        files = source_files(folder)
        if not files:
            raise ReportError(f"{folder}: no source files (.cpp, .hpp, CMakeLists.txt, ...) for {name}")
        entries += [(f"code/{name}/{f.relative_to(folder).as_posix()}", f) for f in files]
    taken = {n for n, _ in entries}
    for path, name in sorted(design_files(results_root).items()):
        if name not in taken:
            entries.append((name, path))
            taken.add(name)
    entries.append(("answers.md", Path(answers_path)))
    manifest = ["# code.zip: every file with its size in bytes (report.sh --hand-in)", ""]
    manifest += [f"{p.stat().st_size:>10}  {n}" for n, p in entries]
    if unresolved:
        manifest += ["", "# runs whose program's sources were not found: " + "; ".join(unresolved)]
    out = results_root / "hand-in" / "code.zip"
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".zip.tmp")
    try:
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as z:
            for n, p in entries:
                z.write(p, n)
            z.writestr("MANIFEST.txt", "\n".join(manifest) + "\n")
    except OSError as e:
        tmp.unlink(missing_ok=True)
        raise ReportError(f"cannot write {out}: {e.strerror}") from None
    tmp.replace(out)
    return out, [(n, p.stat().st_size) for n, p in entries], unresolved, sorted(found)
