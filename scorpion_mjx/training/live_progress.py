"""Progress lines between evals: env steps, env steps/s and ETA every ``every_s`` seconds.

Brax's ``ppo.train`` hands control back to the host only at evals (``progress_fn``); a whole
eval interval (on the ``cpu`` preset 256k env steps, about 5 minutes on 2 cores) runs as one
compiled ``training_epoch``. To say something in between, the training env's outermost wrapper
calls :meth:`LiveProgress.add` through ``jax.debug.callback`` once per batched env step, with
no operands (nothing is copied off the device), and the reporter prints at most one line per
``every_s`` seconds (``TrainConfig.progress_every_s``). The runner turns this on where JAX
runs on the CPU, where a host callback costs microseconds beside a control step of
milliseconds; on an accelerator it would stall the device once per env step, and there the
evals are minutes apart at most anyway.

Brax also steps the same env in its evaluator, so the reporter counts only between
:meth:`start_interval` (the runner calls it when an eval's ``progress_fn`` returns) and
:meth:`end_interval` (Brax's ``policy_params_fn``, right after the training epoch).
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from typing import Any

from scorpion_mjx.training.progress import format_duration


class LiveProgress:
    """Counts training env steps from a host callback and prints a rate-limited line.

    ``total_steps`` is the run's target (global env steps); ``eval_estimate_s(k)`` gives the
    seconds ``k`` more evals take (the ETA adds them; None = not counted). ``clock`` and
    ``emit`` are for tests.
    """

    def __init__(
        self,
        total_steps: int,
        every_s: float,
        emit: Callable[[str], None] = print,
        clock: Callable[[], float] = time.monotonic,
        eval_estimate_s: Callable[[float], float] | None = None,
    ) -> None:
        if not every_s > 0:
            raise ValueError(f"every_s must be > 0, got {every_s}")
        self.total_steps = int(total_steps)
        self.every_s = float(every_s)
        self._emit = emit
        self._clock = clock
        self._eval_estimate_s = eval_estimate_s
        self._lock = threading.Lock()
        self._active = False
        self._step0 = 0  # global env steps at the interval's start
        self._next_eval = 0  # global env steps of the interval's end
        self._counted = 0  # env steps counted in this interval
        self._t_first: float | None = None  # first callback of the interval (compile is over)
        self._n_first = 0
        self._t_last_line = 0.0
        self.lines = 0

    def start_interval(self, global_step: int, next_eval_step: int) -> None:
        """Training resumes at ``global_step``; the next eval comes at ``next_eval_step``."""
        with self._lock:
            self._active = True
            self._step0, self._next_eval = int(global_step), int(next_eval_step)
            self._counted, self._t_first, self._n_first = 0, None, 0
            self._t_last_line = self._clock()

    def end_interval(self) -> None:
        """The training epoch has returned: stop counting (the evaluator steps next)."""
        with self._lock:
            self._active = False

    def add(self, env_steps: int, *_: Any) -> None:
        """``env_steps`` more env steps were taken (called from the training env's step)."""
        with self._lock:
            if not self._active:
                return
            now = self._clock()
            self._counted += int(env_steps)
            if self._t_first is None:
                # The interval's first batched step ends after the epoch compiled and ran it:
                # the rate is measured from here, over the steps that follow, and the first
                # line comes ``every_s`` later.
                self._t_first, self._n_first, self._t_last_line = now, self._counted, now
                return
            if now - self._t_last_line < self.every_s:
                return
            self._t_last_line = now
            line = self._line(now)
        self.lines += 1
        self._emit(line)

    def _line(self, now: float) -> str:
        step = min(self._step0 + self._counted, self._next_eval)
        pct = 100.0 * step / self.total_steps if self.total_steps else 0.0
        parts = [f"  training: step {step:,}/{self.total_steps:,} ({pct:4.1f}%)"]
        elapsed = now - self._t_first if self._t_first is not None else 0.0
        rate = (self._counted - self._n_first) / elapsed if elapsed > 0 else 0.0
        if rate > 0:
            parts.append(f"{rate:,.0f} env steps/s")
            to_eval = max(self._next_eval - step, 0) / rate
            parts.append(f"next eval in {format_duration(to_eval)}")
            remaining = max(self.total_steps - step, 0)
            eta = remaining / rate
            if self._eval_estimate_s is not None and self._next_eval > self._step0:
                evals_left = math.ceil(remaining / (self._next_eval - self._step0))
                eta += self._eval_estimate_s(evals_left)
            parts.append(f"ETA {format_duration(eta)}")
        return " | ".join(parts)
