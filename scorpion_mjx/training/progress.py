"""Progress a person can follow: one line per eval, a CSV, TensorBoard scalars, a PNG.

Timing. Brax's first ``progress_fn`` call (step 0) comes after env reset and the first eval
were compiled and run; the training epoch is compiled inside the first training interval. With
Brax's evals off (``run_evals=False``) there is no step-0 call: the first interval then starts at
Brax's initial ``policy_params_fn`` (``mark_training_start``) and its call is an interval like
any other (trained, timed and recorded, on a resumed run too). JAX
reports every trace, lowering and XLA compile through ``jax.monitoring``; ``CompileTimer``
sums those durations, so compile time is reported apart from training time, and env steps/s
are computed over training time alone (interval wall time minus compile time minus eval time).

Distances. Brax's evaluator *sums* each env metric over an episode and averages over eval
episodes, so ``eval/episode_distance_cm`` is the summed distance; the per-step mean distance is
that divided by ``eval/avg_episode_length``. The final distance comes from the
``final_distance_cm`` metric that ``FinalDistanceWrapper`` (runner.py) adds: the distance at the
last step of each episode, zero elsewhere, so its episode sum is the final distance.
"""

from __future__ import annotations

import csv
import math
import os
import sys
import threading
import time
from pathlib import Path
from typing import Any

from scorpion_mjx.figures import save_figure

CSV_NAME = "progress.csv"
PNG_NAME = "learning_curve.png"
TB_DIR = "tensorboard"

CSV_FIELDS = (
    "env_steps",
    "wall_s",
    "train_s",
    "compile_s",
    "eval_s",
    "env_steps_per_s",
    "eval_return",
    "eval_return_std",
    "final_distance_cm",
    "mean_distance_cm",
    "episode_length",
    "invalid_episodes",
)

_COMPILE_EVENTS = (
    "/jax/core/compile/jaxpr_trace_duration",
    "/jax/core/compile/jaxpr_to_mlir_module_duration",
    "/jax/core/compile/backend_compile_duration",
)


class CompileTimer:
    """JAX trace + lowering + XLA compile time while active (a context manager).

    Each ``jax.monitoring`` duration event becomes an interval ``[end - duration, end]`` on the
    ``time.monotonic`` clock; nested events (a trace inside a trace) are merged, so time is
    never counted twice, and ``between(a, b)`` gives the compile time inside a window.
    """

    def __init__(self) -> None:
        self._intervals: list[tuple[float, float]] = []
        self._lock = threading.Lock()

    def _listener(self, event: str, duration: float, **_: Any) -> None:
        if event in _COMPILE_EVENTS:
            end = time.monotonic()
            with self._lock:
                self._intervals.append((end - float(duration), end))

    def between(self, a: float = -math.inf, b: float = math.inf) -> float:
        with self._lock:
            spans = sorted((max(s, a), min(e, b)) for s, e in self._intervals)
        total, cur_s, cur_e = 0.0, None, None
        for s, e in spans:
            if e <= s:
                continue
            if cur_e is None or s > cur_e:
                if cur_e is not None:
                    total += cur_e - cur_s
                cur_s, cur_e = s, e
            else:
                cur_e = max(cur_e, e)
        if cur_e is not None:
            total += cur_e - cur_s
        return total

    @property
    def total_s(self) -> float:
        return self.between()

    def __enter__(self) -> CompileTimer:
        import jax.monitoring

        jax.monitoring.register_event_duration_secs_listener(self._listener)
        return self

    def __exit__(self, *exc: Any) -> None:
        import jax.monitoring

        try:
            jax.monitoring.unregister_event_duration_listener(self._listener)
        except (AssertionError, ValueError, KeyError):
            pass


def format_duration(s: float) -> str:
    """``"1h02m"``, ``"4m05s"``, ``"12s"``; ``"?"`` for an unknown time."""
    if not math.isfinite(s) or s < 0:
        return "?"
    s = int(round(s))
    h, rem = divmod(s, 3600)
    m, sec = divmod(rem, 60)
    return f"{h}h{m:02d}m" if h else (f"{m}m{sec:02d}s" if m else f"{sec}s")


def _num(metrics: dict[str, Any], key: str) -> float | None:
    if key not in metrics:
        return None
    try:
        return float(metrics[key])
    except (TypeError, ValueError):
        return None


def summarize_eval(metrics: dict[str, Any]) -> dict[str, float | None]:
    """The numbers a person wants from Brax's eval metrics (None where not reported)."""
    length = _num(metrics, "eval/avg_episode_length")
    summed = _num(metrics, "eval/episode_distance_cm")
    mean_dist = summed / length if summed is not None and length else None
    invalid = _num(metrics, "eval/episode_invalid")
    return {
        "eval_return": _num(metrics, "eval/episode_reward"),
        "eval_return_std": _num(metrics, "eval/episode_reward_std"),
        "final_distance_cm": _num(metrics, "eval/episode_final_distance_cm"),
        "mean_distance_cm": mean_dist,
        "episode_length": length,
        "invalid_episodes": invalid,
    }


class ProgressLogger:
    """Turns Brax ``progress_fn`` calls into printed lines, CSV rows and TensorBoard scalars."""

    def __init__(
        self,
        run_dir: str | os.PathLike,
        total_steps: int,
        step_offset: int = 0,
        num_evals: int = 0,
        compile_timer: CompileTimer | None = None,
        stream: Any = None,
        tensorboard: bool = True,
    ) -> None:
        self.run_dir = Path(run_dir)
        self.total_steps = int(total_steps)
        self.offset = int(step_offset)
        self.num_evals = int(num_evals)
        self.timer = compile_timer or CompileTimer()
        self.stream = stream or sys.stdout
        self.t0 = time.monotonic()
        self._last_t = self.t0
        self._epoch_end: float | None = None
        self._last_step: int | None = None
        self.train_s = 0.0
        self.eval_s = 0.0
        self.trained_steps = 0
        self.intervals = 0  # calls that followed training (every call but a step-0 eval)
        self.calls = 0
        self.first_call_s: float | None = None
        self.rows: list[dict[str, Any]] = []
        self._csv_path = self.run_dir / CSV_NAME
        if self.offset and self._csv_path.exists():
            self._truncate_csv(self.offset)
        self._writer = None
        if tensorboard:
            try:
                from tensorboardX import SummaryWriter

                self._writer = SummaryWriter(
                    str(self.run_dir / TB_DIR), purge_step=self.offset or None
                )
            except Exception as exc:  # pragma: no cover - optional
                self.print(f"(TensorBoard logging off: {exc})")

    def _truncate_csv(self, last_step: int) -> None:
        """Drop rows past the checkpoint a resumed run restarts from (e.g. after a fallback)."""
        with open(self._csv_path, newline="") as fh:
            rows = list(csv.DictReader(fh))
        keep = [r for r in rows if r.get("env_steps") and float(r["env_steps"]) <= last_step]
        if len(keep) != len(rows):
            with open(self._csv_path, "w", newline="") as fh:
                w = csv.DictWriter(fh, fieldnames=CSV_FIELDS, extrasaction="ignore")
                w.writeheader()
                w.writerows(keep)

    def print(self, msg: str) -> None:
        print(msg, file=self.stream, flush=True)

    # ------------------------------------------------------------------------------------
    def mark_training_start(self) -> None:
        """Call when Brax's training loop starts (its initial ``policy_params_fn``).

        Where an initial eval already called ``progress_fn(0)`` this changes nothing. Without
        one (``run_evals=False``) the first interval is timed from here, and the setup before
        it (env reset, compiles, a resumed run's restore) is ``first_call_s``.
        """
        if self._last_step is None:
            now = time.monotonic()
            self.first_call_s = now - self.t0
            self._last_t, self._last_step = now, 0

    def mark_epoch_end(self) -> None:
        """Call when a training epoch has returned (Brax's ``policy_params_fn``)."""
        self._epoch_end = time.monotonic()

    def __call__(self, step: int, metrics: dict[str, Any]) -> dict[str, Any]:
        now = time.monotonic()
        global_step = self.offset + int(step)
        self.calls += 1
        summary = summarize_eval(metrics)
        first = self._last_step is None  # the initial (step-0) eval, not an interval
        eval_time = _num(metrics, "eval/epoch_eval_time") or 0.0
        epoch_end = self._epoch_end if self._epoch_end is not None else now - eval_time
        if first:
            self.first_call_s = now - self.t0
            sps = None
        else:
            d_steps = int(step) - self._last_step
            window = max(epoch_end - self._last_t, 0.0)
            train_time = max(window - self.timer.between(self._last_t, epoch_end), 1e-6)
            self.train_s += train_time
            self.trained_steps += d_steps
            self.intervals += 1
            sps = d_steps / train_time
        # Eval time without its compile (the first eval compiles, and Brax's evaluator
        # recompiles once more when the params' sharding changes after the first epoch).
        eval_start = max(now - eval_time, epoch_end if not first else -math.inf)
        self.eval_s += max(eval_time - self.timer.between(eval_start, now), 0.0)
        row = {
            "env_steps": global_step,
            "wall_s": now - self.t0,
            "train_s": self.train_s,
            "compile_s": self.timer.total_s,
            "eval_s": self.eval_s,
            "env_steps_per_s": sps,
            **summary,
        }
        mirror = _num(metrics, "training/mirror_loss")  # training/mirror_loss.py, when on
        if mirror is not None:
            row["mirror_loss"] = mirror
        to_controller = _num(metrics, "training/controller_loss")  # training/controller_loss.py
        if to_controller is not None:
            row["controller_loss"] = to_controller
        self._last_t, self._last_step, self._epoch_end = now, int(step), None
        self._print_line(row, first)
        # A resumed run's step-0 eval repeats the checkpoint's: print it, record it once.
        if not (first and self.offset > 0):
            self._record(row, metrics, global_step)
        return row

    def _print_line(self, row: dict[str, Any], first: bool) -> None:
        step = row["env_steps"]
        pct = 100.0 * step / self.total_steps if self.total_steps else 0.0
        parts = [
            f"[eval {self.calls}/{self.num_evals}] step {step:,}/{self.total_steps:,} ({pct:4.1f}%)"
        ]
        if first:
            parts.append(
                f"setup+compile+first eval {row['wall_s']:.1f}s (compile {row['compile_s']:.1f}s)"
            )
        else:
            parts.append(f"{row['env_steps_per_s']:,.0f} env steps/s")
            if self.calls == 1:
                # an interval as the first call: no initial eval, so say what its line would have
                parts.append(
                    f"setup {self.first_call_s:.1f}s before training, "
                    f"compile {row['compile_s']:.1f}s"
                )
        if row["eval_return"] is not None:
            std = row["eval_return_std"]
            parts.append(
                f"return {row['eval_return']:.2f}" + (f" ± {std:.2f}" if std is not None else "")
            )
        dist = []
        if row["final_distance_cm"] is not None:
            dist.append(f"final {row['final_distance_cm']:.1f} cm")
        if row["mean_distance_cm"] is not None:
            dist.append(f"mean {row['mean_distance_cm']:.1f} cm")
        if dist:
            parts.append("distance " + ", ".join(dist))
        if row.get("mirror_loss") is not None:
            parts.append(f"mirror loss {row['mirror_loss']:.4f}")
        if row.get("controller_loss") is not None:
            parts.append(f"controller loss {row['controller_loss']:.4f}")
        if row["invalid_episodes"]:
            parts.append(f"invalid {row['invalid_episodes']:.2f}/episode")
        if not first:
            parts.append(f"ETA {format_duration(self.eta_s(step))}")
        self.print(" | ".join(parts))

    def estimate_s(self, env_steps: float, evals: float) -> float:
        """Seconds to train ``env_steps`` more and run ``evals`` more evals, at the training
        rate so far (compile excluded) and the mean eval time so far; NaN before training."""
        if self.trained_steps <= 0 or self.train_s <= 0:
            return float("nan")
        per_eval = self.eval_s / max(self.calls, 1)
        return env_steps / (self.trained_steps / self.train_s) + evals * per_eval

    def eta_s(self, global_step: int) -> float:
        remaining = max(self.total_steps - global_step, 0)
        remaining_evals = remaining / max(self.trained_steps / max(self.intervals, 1), 1)
        return self.estimate_s(remaining, remaining_evals)

    def _record(self, row: dict[str, Any], metrics: dict[str, Any], global_step: int) -> None:
        self.rows.append(row)
        new = not self._csv_path.exists()
        with open(self._csv_path, "a", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=CSV_FIELDS, extrasaction="ignore")
            if new:
                w.writeheader()
            w.writerow({k: ("" if row.get(k) is None else row[k]) for k in CSV_FIELDS})
        if self._writer is not None:
            for k, v in row.items():
                if v is not None and k != "env_steps":
                    self._writer.add_scalar(f"progress/{k}", v, global_step)
            for k in metrics:
                x = _num(metrics, k)
                if x is not None and math.isfinite(x):
                    self._writer.add_scalar(k, x, global_step)
            self._writer.flush()

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None


def _cell(v: str | None) -> float | None:
    try:
        return float(v) if v not in ("", None) else None
    except ValueError:
        return None


def read_csv(path: str | os.PathLike) -> list[dict[str, float | None]]:
    """Rows of ``progress.csv`` as floats; an empty or unreadable cell is None.

    Unreadable cells happen when a run is killed while writing its last line; the rows before
    it are still the run's curve, so plots, comparisons and sweeps use them rather than fail.
    """
    with open(path, newline="") as fh:
        return [{k: _cell(v) for k, v in r.items() if k is not None} for r in csv.DictReader(fh)]


def plot_learning_curve(
    run_dir: str | os.PathLike, out: str | os.PathLike | None = None
) -> Path | None:
    """PNG of eval return and distance vs env steps from ``progress.csv`` (None if empty)."""
    run_dir = Path(run_dir)
    csv_path = run_dir / CSV_NAME
    if not csv_path.exists():
        return None
    rows = [r for r in read_csv(csv_path) if r.get("env_steps") is not None]
    if not rows:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps = [r["env_steps"] for r in rows]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    ret = [r.get("eval_return") for r in rows]
    std = [r.get("eval_return_std") or 0.0 for r in rows]
    if any(v is not None for v in ret):
        xs = [s for s, v in zip(steps, ret, strict=True) if v is not None]
        ys = [v for v in ret if v is not None]
        es = [e for e, v in zip(std, ret, strict=True) if v is not None]
        ax1.plot(xs, ys, "o-", label="eval return")
        ax1.fill_between(
            xs,
            [y - e for y, e in zip(ys, es, strict=True)],
            [y + e for y, e in zip(ys, es, strict=True)],
            alpha=0.2,
        )
    ax1.set_xlabel("env steps")
    ax1.set_ylabel("episode return")
    ax1.grid(alpha=0.3)
    for key, label in (("final_distance_cm", "final"), ("mean_distance_cm", "mean over episode")):
        vals = [(s, r.get(key)) for s, r in zip(steps, rows, strict=True)]
        vals = [(s, v) for s, v in vals if v is not None]
        if vals:
            ax2.plot([s for s, _ in vals], [v for _, v in vals], "o-", label=label)
    ax2.set_xlabel("env steps")
    ax2.set_ylabel("distance to waypoint (cm)")
    ax2.grid(alpha=0.3)
    if ax2.get_lines():
        ax2.legend()
    if not ax1.get_lines() and not ax2.get_lines():
        # run_evals off (the fast and robust presets): the curve is the criterion check's
        # or the sweep's (evaluation.sweep RUN_DIR), not Brax's evals
        for ax in (ax1, ax2):
            ax.text(0.5, 0.5, "no Brax evals in this run\n(see its criterion check or sweep)",
                    ha="center", va="center", transform=ax.transAxes, color="0.4")  # fmt: skip
    fig.suptitle(run_dir.name)
    return save_figure(fig, out or run_dir / PNG_NAME, dpi=100)
