#!/usr/bin/env python3
"""Opens a report page in headless Chromium and checks it as a reader would see it.

  browser_check.py PAGE --sections ex01,ex02,... [--suspect ANCHOR_OR_CELL] [--screenshot OUT.png]
                   [--shown ID:TEXT] [--image ID:SRC_END] [--video ID:SRC_END]

Checks, failing with one line each:
- every src/href in the page is relative (or a #fragment) and resolves to a file on disk;
- in Chromium (name resolution mapped to nothing, so nothing could leave the machine):
  every image loaded (naturalWidth > 0), every resource the page fetched is a file: URL,
  every video's source exists, each expected section is there, and each element named
  by --suspect is marked suspect in a way that does not depend on colour (a dashed
  border and the word SUSPECT or the ⚠ sign);
- headings go in order (no level skipped) and every image has alt text;
- each --shown ID:TEXT: the element of that id is on screen and its visible text holds
  TEXT; each --image / --video ID:SRC_END: inside the element of that id an image that
  loaded / a video that can play (its metadata read: a duration) whose src ends so, on
  screen (repeatable);
- a screenshot is not blank (its pixels vary, it is not all background).
"""
import argparse
import html.parser
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from urllib.parse import unquote, urlparse

CHECK_SCRIPT = r"""
<script>
window.addEventListener('load', () => {
  const out = {images: [], resources: [], sections: [], suspect: {}, videos: []};
  for (const img of document.images) out.images.push({src: img.getAttribute('src'), ok: img.complete && img.naturalWidth > 0, alt: img.alt});
  for (const e of performance.getEntriesByType('resource')) out.resources.push(e.name);
  for (const s of document.querySelectorAll('section[id]')) out.sections.push(s.id);
  out.headings = Array.from(document.querySelectorAll('h1, h2, h3, h4, h5, h6')).map(h => Number(h.tagName[1]));
  for (const v of document.querySelectorAll('video')) out.videos.push(v.getAttribute('src'));
  const onScreen = (el) => { const r = el.getBoundingClientRect(); return getComputedStyle(el).display !== 'none' && r.width > 0 && r.height > 0; };
  out.shown = {};
  for (const [id, text] of (window.SHOWN || [])) {
    const el = document.getElementById(id);
    out.shown[id + ':' + text] = el ? {visible: onScreen(el), has: el.innerText.includes(text)} : null;
  }
  out.media = {};
  for (const [kind, id, end] of (window.MEDIA || [])) {
    const el = document.getElementById(id);
    const found = el ? Array.from(el.querySelectorAll(kind === 'image' ? 'img' : 'video')).filter(m => (m.getAttribute('src') || '').endsWith(end)) : [];
    out.media[kind + ' ' + id + ':' + end] = el === null ? null : found.map(m => ({visible: onScreen(m),
      ok: kind === 'image' ? (m.complete && m.naturalWidth > 0) : (m.readyState >= 1 && m.duration > 0),
      detail: kind === 'image' ? m.naturalWidth : ('readyState ' + m.readyState + ', duration ' + m.duration + ', error ' + (m.error ? m.error.code : 'none'))}));
  }
  for (const id of (window.SUSPECT_IDS || [])) {
    const el = document.getElementById(id) || document.querySelector('[data-cell="' + id + '"]');
    if (!el) { out.suspect[id] = null; continue; }
    const marked = el.querySelector('.alert-suspect, .badge-suspect') || (el.matches('.cell-suspect') ? el : null);
    const style = marked ? getComputedStyle(marked) : null;
    out.suspect[id] = marked ? {text: el.innerText.slice(0, 400), border: style.borderTopStyle + ' ' + style.outlineStyle,
                               visible: style.display !== 'none' && marked.getBoundingClientRect().height > 0} : {text: el.innerText.slice(0, 200), border: '', visible: false};
  }
  const pre = document.createElement('pre'); pre.id = 'browser-check';
  pre.textContent = JSON.stringify(out); document.body.appendChild(pre);
});
</script>
"""


class Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.links = []

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if name in ("src", "href") and value is not None:
                self.links.append((tag, value))


def fail(message):
    print(f"browser_check: {message}", file=sys.stderr)
    sys.exit(1)


def chromium():
    for name in ("chromium", "chromium-browser"):
        if shutil.which(name):
            return shutil.which(name)
    fail("chromium not installed (scripts/install-deps.sh installs it)")


FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--host-resolver-rules=MAP * ~NOTFOUND",
         "--allow-file-access-from-files", "--virtual-time-budget=15000", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]


def run_chromium(args, timeout=240):
    return subprocess.run([chromium(), *FLAGS, *args], capture_output=True, text=True, timeout=timeout)


def check_links(page):
    parser = Links()
    parser.feed(page.read_text(encoding="utf-8"))
    for tag, link in parser.links:
        url = urlparse(link)
        if url.scheme or link.startswith("//"):
            fail(f"{page}: <{tag}> links outside the page's folder tree: {link}")
        if not url.path:
            continue  # a #fragment
        target = (page.parent / unquote(url.path)).resolve()
        if not target.exists():
            fail(f"{page}: broken link <{tag}> {link} (no {target})")
    return parser.links


def page_requests(netlog):
    """URLs the page itself asked Chromium's network stack for (its network isolation key
    is the page's file:// origin; Chromium's own background requests have other keys)."""
    try:
        events = json.loads(netlog.read_text(encoding="utf-8")).get("events", [])
    except (OSError, json.JSONDecodeError) as e:
        fail(f"Chromium's network log {netlog} unreadable: {e}")
    urls = []
    for e in events:
        params = e.get("params") or {}
        if "url" in params and "file://" in str(params.get("network_isolation_key", "")):
            urls.append(params["url"])
    return sorted(set(urls))


def check_in_browser(page, sections, suspect, shown=(), media=()):
    with tempfile.NamedTemporaryFile("w", suffix=".html", dir=page.parent, delete=False, encoding="utf-8") as f:
        text = page.read_text(encoding="utf-8")
        ids = json.dumps(suspect)
        extra = f"window.SHOWN = {json.dumps(list(shown))}; window.MEDIA = {json.dumps(list(media))};"
        f.write(text.replace("</body>", f"<script>window.SUSPECT_IDS = {ids}; {extra}</script>{CHECK_SCRIPT}</body>"))
        probe = Path(f.name)
    netlog = probe.with_suffix(".netlog.json")
    try:
        done = run_chromium(["--dump-dom", f"--log-net-log={netlog}", probe.as_uri()])
        requests = page_requests(netlog)
    finally:
        probe.unlink()
        netlog.unlink(missing_ok=True)
    dom = done.stdout
    start = dom.find('<pre id="browser-check">')
    if start < 0:
        fail(f"{page}: the page's check did not run in Chromium (exit {done.returncode}): {done.stderr[-400:]}")
    payload = dom[start + len('<pre id="browser-check">'):dom.find("</pre>", start)]
    result = json.loads(html.unescape(payload))
    for img in result["images"]:
        if not img["ok"]:
            fail(f"{page}: image {img['src']} did not load in Chromium")
        if not img["alt"].strip():
            fail(f"{page}: image {img['src']} has no alt text")
    for url in result["resources"] + requests:
        if not url.startswith(("file:", "data:")):
            fail(f"{page}: the page requested {url}: a request that would leave the machine")
    result["requests"] = requests
    previous = 0
    for level in result["headings"]:
        if level > previous + 1:
            fail(f"{page}: heading levels skip from h{previous} to h{level} (screen readers navigate by them)")
        previous = level
    for s in sections:
        if s not in result["sections"]:
            fail(f"{page}: no section '{s}' (sections: {', '.join(result['sections'])})")
    for ident, found in result["suspect"].items():
        if found is None:
            fail(f"{page}: no element '{ident}' to check for the suspect mark")
        if not found["visible"] or "dashed" not in found["border"] or not ("SUSPECT" in found["text"] or "⚠" in found["text"]):
            fail(f"{page}: '{ident}' is not marked suspect without colour: {found}")
    for key, found in result["shown"].items():
        if found is None or not found["visible"] or not found["has"]:
            fail(f"{page}: --shown {key}: {'no such element' if found is None else found}")
    for key, found in result["media"].items():
        if found is None:
            fail(f"{page}: {key}: no element of that id")
        if not any(m["visible"] and m["ok"] for m in found):
            fail(f"{page}: {key}: not shown ({found or 'no such file in the element'})")
    return result


def split_pair(text, option):
    ident, sep, value = text.partition(":")
    if not sep or not ident or not value:
        fail(f"{option} '{text}': expected ID:VALUE")
    return ident, value


def check_screenshot(page, out, width=1280, height=1800):
    done = run_chromium([f"--screenshot={out}", f"--window-size={width},{height}", page.as_uri()])
    if not out.is_file():
        fail(f"{page}: Chromium wrote no screenshot (exit {done.returncode}): {done.stderr[-400:]}")
    import matplotlib.image  # Debian python3-matplotlib reads PNG without PIL
    pixels = matplotlib.image.imread(str(out))[..., :3]
    background = pixels[0, 0]
    differs = (abs(pixels - background).sum(axis=2) > 0.1).mean()
    if pixels.std() < 0.02 or differs < 0.01:
        fail(f"{page}: the screenshot {out} is blank (sd {pixels.std():.4f}, {100 * differs:.2f} % non-background)")
    return pixels.std(), differs


def main():
    p = argparse.ArgumentParser()
    p.add_argument("page", type=Path)
    p.add_argument("--sections", default="")
    p.add_argument("--suspect", default="")
    p.add_argument("--screenshot", type=Path)
    p.add_argument("--shown", action="append", default=[])
    p.add_argument("--image", action="append", default=[])
    p.add_argument("--video", action="append", default=[])
    a = p.parse_args()
    page = a.page.resolve()
    if not page.is_file():
        fail(f"no page {page}")
    links = check_links(page)
    sections = [s for s in a.sections.split(",") if s]
    suspect = [s for s in a.suspect.split(",") if s]
    shown = [split_pair(s, "--shown") for s in a.shown]
    media = [("image", *split_pair(s, "--image")) for s in a.image] + [("video", *split_pair(s, "--video")) for s in a.video]
    result = check_in_browser(page, sections, suspect, shown, media)
    shot = a.screenshot or page.with_name(page.stem + "_screenshot.png")
    sd, differs = check_screenshot(page, shot)
    print(f"browser_check: {page.name}: {len(links)} links resolve, {len(result['images'])} images loaded, "
          f"{len(result['videos'])} videos, no network request (net log), sections ok, "
          f"{len(suspect)} suspect marks, {len(shown)} texts and {len(media)} media shown, screenshot sd {sd:.3f} ({100 * differs:.0f} % non-background)")


if __name__ == "__main__":
    main()
