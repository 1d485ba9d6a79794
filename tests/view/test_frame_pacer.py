"""The replay's frame pacing: a loop ticking at the policy rate streams the frame rate asked for."""

from __future__ import annotations

import pytest

from linkforge.view.replay_mode import FPS, FramePacer


def frames_sent(loop_hz: float, fps: float, seconds: float = 10.0) -> int:
    pacer = FramePacer(fps, 0.0)
    ticks = int(round(seconds * loop_hz))
    return sum(pacer.due((k + 1) / loop_hz) for k in range(ticks))


@pytest.mark.parametrize("loop_hz", [50.0, 40.0, 100.0, 60.0])
def test_frames_per_second_match_the_target(loop_hz):
    # 50 Hz is the replay's policy loop (dt 20 ms); waiting 1/FPS after each frame sent 25 a second there
    assert frames_sent(loop_hz, FPS) == pytest.approx(10 * FPS, abs=1)


def test_a_slow_loop_sends_a_frame_every_tick_and_no_burst_after_a_stall():
    assert frames_sent(20.0, FPS) == 200  # slower than FPS: every tick
    pacer = FramePacer(FPS, 0.0)
    assert pacer.due(0.0)  # the first tick sends
    sent = [pacer.due(t) for t in (5.0, 5.001, 5.002, 5.003)]  # 5 s stalled: at most 2 owed
    assert sent == [True, True, False, False]


def test_restart_after_a_pause_sends_at_once_and_owes_nothing():
    pacer = FramePacer(FPS, 0.0)
    pacer.restart(100.0)
    assert pacer.due(100.0) and not pacer.due(100.001)
