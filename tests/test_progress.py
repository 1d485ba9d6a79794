"""linkforge.progress: the time left on long work, from the pace so far."""

import pytest

from linkforge.progress import duration, time_left


def test_time_left_is_the_remaining_iterations_at_this_process_pace():
    assert time_left(0, 10, 400, 50.0) == pytest.approx(390 * 5.0)
    assert time_left(200, 210, 400, 50.0) == pytest.approx(190 * 5.0)  # a resumed run: only its own iterations
    assert time_left(0, 400, 400, 2000.0) == 0.0
    assert time_left(5, 5, 400, 10.0) is None and time_left(0, 3, 400, 0.0) is None


def test_duration_reads_as_a_person_would_say_it():
    assert [duration(x) for x in (None, float("nan"), 4.4, 59.4, 61, 754, 3599, 3600, 7890)] == \
        ["?", "?", "4 s", "59 s", "1 min", "13 min", "1 h 00 min", "1 h 00 min", "2 h 12 min"]
