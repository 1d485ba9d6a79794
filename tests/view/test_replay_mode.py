"""The replay mode in chromium: a shipped policy walks, the page's command sliders steer it, and
the plots fill."""

from __future__ import annotations

import numpy as np
import pytest

from linkforge.view.browser import wait_for
from linkforge.view.source import resolve
from tests.conftest import ROOT
from tests.view._pages import assert_page_ok, save_screenshot

POLICY = ROOT / "examples" / "policies" / "bennett"


@pytest.mark.slow
def test_replay_walks_and_follows_the_command(session_of, new_page):
    s = session_of(resolve(POLICY), command=(0.6, 0.0, 0.0))
    v = s.view
    page = new_page()
    page.open(s.url)
    assert_page_ok(page)
    for label in ("vx (m/s)", "vy (m/s)", "yaw rate (rad/s)"):
        assert page.control(label).locator("[role=slider]").count() == 1, label
    t0, p0 = v.sim_time, v.base_position()
    assert wait_for(lambda: v.sim_time - t0 >= 2.0, 60)
    p1 = v.base_position()
    assert p1[0] - p0[0] > 0.4, (p0, p1)  # 2 s at 0.6 m/s forward
    assert v.frames > 10 and len(v.hist["power"]) > 50 and max(v.hist["power"]) > 0

    # Command backwards from the page: the env's command follows, and so does the robot.
    page.set_number("vx (m/s)", -0.6)
    assert wait_for(lambda: v.command()[0] == -0.6, 10)
    # the slider's value arrives before its callback has set the env's command (seen on a loaded machine)
    assert wait_for(lambda: abs(float(v.env.commands.commands[0, 0]) + 0.6) < 1e-6, 10)
    t1, p1 = v.sim_time, v.base_position()
    assert wait_for(lambda: v.sim_time - t1 >= 3.0, 60)
    p2 = v.base_position()
    assert p2[0] < p1[0] - 0.2, (p1, p2)
    assert np.isfinite(v.fps) and page.page.locator("canvas").count() >= 3  # scene + two plots
    page.page.wait_for_timeout(500)
    assert page.errors == []
    save_screenshot(page, "view_replay.png")
    page.page.close()
