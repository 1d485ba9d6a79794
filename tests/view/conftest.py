"""Browser tests of `linkforge view`: a real viser server and Debian's chromium (driven by playwright).

Set LINKFORGE_VIEW_SCREENSHOTS=DIR to have each mode's test save its screenshot there (the docs'
images: `LINKFORGE_VIEW_SCREENSHOTS=docs/img .venv/bin/python -m pytest tests/view -q`).
"""

from __future__ import annotations

import pytest

from linkforge.view.browser import browser
from tests.view._pages import free_port


@pytest.fixture(scope="module")
def new_page():
    """A factory of fresh tabs in one headless chromium per test module."""
    with browser() as new:
        yield new


@pytest.fixture
def session_of():
    """start(Source) on a free port; every session is closed after the test."""
    from linkforge.view.server import start

    made = []

    def make(source, **kw):
        s = start(source, port=free_port(), **kw)
        made.append(s)
        return s

    yield make
    for s in made:
        s.close()
