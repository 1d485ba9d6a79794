"""A headless Debian chromium driven by playwright, for the browser tests, the latency benchmark and
the docs' screenshots. playwright is only the driver: the browser is the system's (`apt-get install
chromium`), never one that playwright downloads."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
import time
from pathlib import Path

from linkforge.errors import require
from linkforge.view.source import ViewError

CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]
# Keep the WebGL drawing buffer after each frame so that the page can read back what it shows, and
# count the frames each WebGL canvas draws (three.js clears the canvas once per frame it renders).
PRESERVE_BUFFER = """
(() => {
  const orig = HTMLCanvasElement.prototype.getContext;
  window.__glFrames = new Map();
  HTMLCanvasElement.prototype.getContext = function (type, attrs) {
    if (type === 'webgl' || type === 'webgl2') attrs = Object.assign({}, attrs || {}, {preserveDrawingBuffer: true});
    const ctx = orig.call(this, type, attrs);
    if (ctx && (type === 'webgl' || type === 'webgl2') && !ctx.__counted) {
      ctx.__counted = true;
      const canvas = this, clear = ctx.clear.bind(ctx);
      window.__glFrames.set(canvas, 0);
      ctx.clear = (mask) => {
        if (mask & ctx.COLOR_BUFFER_BIT && ctx.getParameter(ctx.FRAMEBUFFER_BINDING) === null)
          window.__glFrames.set(canvas, window.__glFrames.get(canvas) + 1);
        return clear(mask);
      };
    }
    return ctx;
  };
})();
"""


def chromium_path() -> str:
    exe = os.environ.get("LINKFORGE_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    if not exe:
        raise ViewError("chromium is not installed: run `apt-get install chromium`")
    return exe


class Page:
    """One browser tab on a view, collecting page errors."""

    def __init__(self, page):
        self.page = page
        self.errors: list[str] = []
        page.on("pageerror", lambda e: self.errors.append(f"pageerror: {e}"))
        page.on("console", lambda m: self.errors.append(f"console.error: {m.text}") if m.type == "error" else None)

    def open(self, url: str, timeout: float = 60.0) -> None:
        self.page.goto(url, timeout=timeout * 1000)
        self.page.wait_for_selector("canvas", timeout=timeout * 1000)
        self.page.wait_for_selector("[role=slider]", timeout=timeout * 1000)  # the GUI has arrived

    def label(self, text: str):
        """The GUI label with this text (viser splits labels into spans at - / . _ for wrapping)."""
        return self.page.locator(f"xpath=//label[normalize-space(string(.))={_xpath_str(text)}]")

    def control(self, label: str):
        """The row of the GUI control with this label."""
        return self.page.locator("div.mantine-Flex-root", has=self.label(label)).last

    def set_number(self, label: str, value: float) -> None:
        """Type a value into a slider's number box, as a user would (viser sends it as it changes;
        Enter then leaves the box)."""
        box = self.control(label).locator("input.mantine-NumberInput-input")
        box.fill(f"{value:g}")
        box.press("Enter")

    def click_button(self, text: str) -> None:
        self.page.get_by_role("button", name=text, exact=True).click()

    def wait_text(self, text: str, timeout: float = 60.0) -> None:
        self.page.wait_for_function("t => document.body.innerText.includes(t)", arg=text, timeout=timeout * 1000)

    def canvas_signature(self) -> list[int]:
        """A 64 x 40 thumbnail of the 3D canvas, RGBA (the canvas is transparent where nothing is drawn)."""
        return self.page.evaluate("""() => {
          const src = [...document.querySelectorAll('canvas')].sort((a, b) => b.width * b.height - a.width * a.height)[0];
          const c = document.createElement('canvas'); c.width = 64; c.height = 40;
          const g = c.getContext('2d'); g.drawImage(src, 0, 0, 64, 40);
          return Array.from(g.getImageData(0, 0, 64, 40).data); }""")

    def dismiss_notifications(self) -> None:
        """Close the toasts (chromium without a GPU gets a 'software WebGL' one)."""
        for b in self.page.locator(".mantine-Notification-root button").all():
            with contextlib.suppress(Exception):
                b.click(timeout=1000)

    def frames_drawn(self) -> int:
        """Frames the largest WebGL canvas has drawn to the screen so far."""
        return self.page.evaluate("""() => { let best = null, n = 0;
          for (const [c, k] of window.__glFrames) if (!best || c.width * c.height > best.width * best.height) { best = c; n = k; }
          return n; }""")

    def screenshot(self, path: Path) -> None:
        """A PNG of the page without toasts (chromium without a GPU gets a 'software WebGL' one)."""
        self.page.add_style_tag(content=".mantine-Notification-root { display: none !important; }")
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        self.page.screenshot(path=str(path))


@contextlib.contextmanager
def browser(width: int = 1280, height: int = 800):
    """A fresh headless chromium (own profile directory, removed afterwards) yielding new Pages."""
    pw = require("playwright.sync_api", "pip install playwright  (the driver only; the browser is Debian's chromium)")
    exe = chromium_path()
    profile = tempfile.mkdtemp(prefix="linkforge-chromium-")
    try:
        with pw.sync_playwright() as p:
            ctx = p.chromium.launch_persistent_context(
                profile, executable_path=exe, headless=True, args=CHROMIUM_ARGS,
                viewport={"width": width, "height": height})
            ctx.add_init_script(PRESERVE_BUFFER)
            try:
                yield lambda: Page(ctx.new_page())
            finally:
                ctx.close()
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def _xpath_str(s: str) -> str:
    if "'" not in s:
        return f"'{s}'"
    return "concat(" + ", \"'\", ".join(f"'{p}'" for p in s.split("'")) + ")"


def wait_for(predicate, timeout: float = 30.0, every: float = 0.05) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(every)
    return bool(predicate())
