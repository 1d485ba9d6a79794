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
# Keep the WebGL drawing buffer after each frame so that the page can read back what it shows.
PRESERVE_BUFFER = """
(() => {
  const orig = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (type, attrs) {
    if (type === 'webgl' || type === 'webgl2') attrs = Object.assign({}, attrs || {}, {preserveDrawingBuffer: true});
    return orig.call(this, type, attrs);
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
        """Type a value into a slider's number box and commit it, as a user would."""
        box = self.control(label).locator("input.mantine-NumberInput-input")
        box.fill(f"{value:g}")
        box.press("Enter")

    def click_button(self, text: str) -> None:
        self.page.get_by_role("button", name=text, exact=True).click()

    def wait_text(self, text: str, timeout: float = 60.0) -> None:
        self.page.wait_for_function("t => document.body.innerText.includes(t)", arg=text, timeout=timeout * 1000)

    def canvas_signature(self) -> list[int]:
        """A 32 x 32 grey thumbnail of the 3D canvas (needs PRESERVE_BUFFER)."""
        return self.page.evaluate("""() => {
          const src = [...document.querySelectorAll('canvas')].sort((a, b) => b.width * b.height - a.width * a.height)[0];
          const c = document.createElement('canvas'); c.width = 32; c.height = 32;
          const g = c.getContext('2d'); g.drawImage(src, 0, 0, 32, 32);
          const d = g.getImageData(0, 0, 32, 32).data; const out = [];
          for (let i = 0; i < d.length; i += 4) out.push((d[i] + d[i + 1] + d[i + 2]) / 3 | 0);
          return out; }""")

    def dismiss_notifications(self) -> None:
        """Close the toasts (chromium without a GPU gets a 'software WebGL' one)."""
        for b in self.page.locator(".mantine-Notification-root button").all():
            with contextlib.suppress(Exception):
                b.click(timeout=1000)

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
