"""Helpers of the browser tests (ports, screenshots, page checks)."""

from __future__ import annotations

import os
import socket
from pathlib import Path


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def save_screenshot(page, name: str) -> None:
    """Save the page as NAME under $LINKFORGE_VIEW_SCREENSHOTS (the docs' images), when set."""
    out = os.environ.get("LINKFORGE_VIEW_SCREENSHOTS")
    if out:
        page.screenshot(Path(out) / name)


def assert_page_ok(page) -> None:
    """At least one canvas, the GUI's sliders, and no page errors."""
    assert page.page.locator("canvas").count() >= 1
    assert page.page.locator("[role=slider]").count() >= 1
    assert page.errors == [], page.errors
