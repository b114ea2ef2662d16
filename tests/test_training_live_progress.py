"""Progress lines between evals (``scorpion_mjx.training.live_progress``), on a fake clock."""

from __future__ import annotations

import pytest

from scorpion_mjx.training.live_progress import LiveProgress

pytestmark = pytest.mark.timeout(60)


class Clock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


def make(every_s: float = 15.0, eval_s: float = 0.0):
    clock, lines = Clock(), []
    live = LiveProgress(
        total_steps=1_000_000,
        every_s=every_s,
        emit=lines.append,
        clock=clock,
        eval_estimate_s=lambda k: k * eval_s,
    )
    return live, clock, lines


def test_a_line_every_interval_with_rate_next_eval_and_eta():
    live, clock, lines = make(eval_s=10.0)
    live.start_interval(0, 250_000)
    clock.t += 60.0  # compiling: no callback yet
    live.add(1000)  # the first batched step: the rate is measured from here
    assert lines == []
    for _ in range(30):  # 1000 env steps per second
        clock.t += 1.0
        live.add(1000)
    # a line 15 s after the compile and every 15 s from there, not every step
    assert len(lines) == 2 and lines[0].startswith("  training: step 16,000/1,000,000"), lines
    assert lines[-1] == (
        "  training: step 31,000/1,000,000 ( 3.1%) | 1,000 env steps/s"
        # (250,000 - 31,000) / 1000 = 219 s; 969 s of steps + 4 evals of 10 s = 1009 s
        " | next eval in 3m39s | ETA 16m49s"
    )


def test_eta_counts_the_remaining_steps_and_evals():
    live, clock, lines = make(every_s=5.0, eval_s=30.0)
    live.start_interval(500_000, 750_000)
    live.add(10_000)
    for _ in range(10):
        clock.t += 1.0
        live.add(10_000)  # 10k env steps/s
    assert len(lines) == 2
    # at 610,000: 390,000 left = 39 s, plus 2 evals (intervals of 250,000) x 30 s = 99 s
    assert "step 610,000/1,000,000" in lines[-1] and lines[-1].endswith("ETA 1m39s"), lines


def test_steps_outside_an_interval_are_not_counted():
    """Brax's evaluator steps the same env: between end_interval and the next start."""
    live, clock, lines = make(every_s=1.0)
    for _ in range(5):  # the first eval, before training starts
        clock.t += 2.0
        live.add(8)
    assert lines == []
    live.start_interval(0, 100_000)
    live.add(64)
    clock.t += 2.0
    live.add(64)
    assert lines and "step 128/" in lines[-1]
    live.end_interval()
    for _ in range(5):  # the eval after the epoch
        clock.t += 2.0
        live.add(8)
    assert len(lines) == 1
    live.start_interval(100_000, 200_000)
    live.add(64)
    clock.t += 2.0
    live.add(64)
    assert "step 100,128/" in lines[-1]


def test_the_step_shown_never_passes_the_next_eval():
    live, clock, lines = make(every_s=1.0)
    live.start_interval(0, 1000)
    live.add(800)
    clock.t += 2.0
    live.add(800)  # Brax rounds intervals to whole updates; the line stays at the eval step
    assert "step 1,000/" in lines[-1]


def test_every_s_must_be_positive():
    with pytest.raises(ValueError, match="every_s must be > 0"):
        LiveProgress(10, every_s=0)
