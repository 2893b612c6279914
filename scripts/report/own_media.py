"""The student's own media: photos of the real robot in RESULTS/ex07_robot_design/photos/
and films of it in RESULTS/ex09_gait_control/videos/ (report.sh --photo FILE and
--video FILE copy them there). A regenerated simulated run never touches these folders
(dofbox/results/result_folder.hpp removes only its own files).

A video cannot be printed: the PDF shows its first frame (a poster, made with ffmpeg
into RESULTS/report/posters/) and its file name."""
import hashlib
import shutil
import subprocess
from pathlib import Path

from results_reader import ReportError

PHOTO_SUFFIXES = (".jpg", ".jpeg", ".png", ".webp")
VIDEO_SUFFIXES = (".mp4", ".webm", ".mov", ".m4v", ".ogv")
# Where each kind goes: (exercise folder, subfolder, suffixes)
PLACES = {"photos": ("ex07_robot_design", "photos", PHOTO_SUFFIXES),
          "videos": ("ex09_gait_control", "videos", VIDEO_SUFFIXES)}


def folder_of(results_root, kind):
    exercise, sub, _ = PLACES[kind]
    return Path(results_root) / exercise / sub


def listed(results_root, kind):
    """The files of `kind` ("photos", "videos"), sorted by name."""
    folder = folder_of(results_root, kind)
    suffixes = PLACES[kind][2]
    if not folder.is_dir():
        return []
    return sorted(p for p in folder.iterdir() if p.is_file() and p.suffix.lower() in suffixes)


class UsageProblem(Exception):
    """A --photo/--video argument that cannot be used (report.sh exits 2)."""


def add(results_root, kind, source):
    """Copies `source` into the folder of `kind`; returns the copy. A file of the same
    name already there is kept: the copy gets a -2, -3, ... suffix."""
    source = Path(source)
    option = "--photo" if kind == "photos" else "--video"
    suffixes = PLACES[kind][2]
    if not source.is_file():
        raise UsageProblem(f"{option} '{source}': no such file")
    if source.suffix.lower() not in suffixes:
        raise UsageProblem(f"{option} '{source}': not a {kind[:-1]} ({', '.join(suffixes)})")
    folder = folder_of(results_root, kind)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        target = folder / source.name
        k = 2
        while target.exists():
            if target.read_bytes() == source.read_bytes():
                return target  # the same file again
            target = folder / f"{source.stem}-{k}{source.suffix}"
            k += 1
        shutil.copy2(source, target)
    except OSError as e:
        raise ReportError(f"{option}: cannot copy '{source}' to {folder}: {e.strerror}") from None
    return target


def poster(video, page_dir):
    """The first frame of `video` as a JPEG under page_dir/posters/ (made once per
    video version), or None when ffmpeg cannot read it."""
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg is None:
        return None
    video = Path(video)
    stat = video.stat()
    tag = hashlib.sha1(f"{video.resolve()}:{stat.st_size}:{stat.st_mtime_ns}".encode()).hexdigest()[:10]
    out = Path(page_dir) / "posters" / f"{video.stem}-{tag}.jpg"
    if out.is_file():
        return out
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp.jpg")
    done = subprocess.run([ffmpeg, "-nostdin", "-loglevel", "error", "-y", "-i", str(video), "-frames:v", "1",
                           "-vf", "scale='min(960,iw)':-2", "-q:v", "4", str(tmp)],
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=60)
    if done.returncode != 0 or not tmp.is_file() or tmp.stat().st_size == 0:
        tmp.unlink(missing_ok=True)
        return None
    tmp.replace(out)
    return out
