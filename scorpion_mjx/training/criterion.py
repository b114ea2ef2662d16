"""Know during training when the paper's criterion is met, without evaluating on the accelerator.

The criterion is the paper's protocol on C MuJoCo: >= 24 of 25 random starts converge (5 cm
margin over the last 10 s of 100 s) on the sweep's *selection* seed
(``scorpion_mjx.evaluation.selection.SELECT_SEED``). Brax's in-training evals are something else
(one 50 s MJX episode per eval env on the accelerator) and, on a fast GPU run, cost a fifth of
its wall time. So a :class:`CriterionWatcher` takes each checkpoint's parameters, exports the
NumPy policy, and steps the 25 runs in a pool of ``spawn``-ed worker processes on the host's CPU
cores while the accelerator keeps training. It always takes the newest checkpoint not yet
checked next (a check never queues behind training); checkpoints it skips are still on disk for
``python -m scorpion_mjx.evaluation.sweep``, which evaluates every one of them.

The run asks :attr:`CriterionWatcher.hit` at each eval interval and, with
``stop_at_criterion``, ends there (``CriterionReached``), exporting the checkpoint that met
the criterion (not the newest one) as the run's policy.
"""

from __future__ import annotations

import json
import os
import threading
import time
import traceback
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

#: Sub-directory of a run that holds the checks' policies and results.
CRITERION_SUBDIR = "criterion"
RESULTS_NAME = "criterion.json"

_T_IMPORT = time.monotonic()


def process_age_s() -> float:
    """Seconds since this process started: "wall from process start" for time to criterion.

    Linux: the process start time in ``/proc/self/stat`` against ``/proc/uptime`` (10 ms
    resolution), so interpreter start-up and imports count. Elsewhere: since this module was
    imported.
    """
    try:
        with open("/proc/self/stat") as fh:
            fields = fh.read().rsplit(")", 1)[1].split()
        start_ticks = int(fields[19])  # field 22 of proc(5); fields[0] is field 3
        with open("/proc/uptime") as fh:
            uptime = float(fh.read().split()[0])
        age = uptime - start_ticks / os.sysconf("SC_CLK_TCK")
        if age >= 0:
            return age
    except (OSError, ValueError, IndexError, AttributeError):
        pass
    return time.monotonic() - _T_IMPORT


@dataclass(frozen=True)
class CriterionSpec:
    """The protocol a checkpoint is checked with: the sweep's defaults (the paper's)."""

    #: Converged runs needed (the paper's result: 24 of 25).
    criterion: int = 24
    runs: int = 25
    steps: int = 1000
    #: Seed of the start draws: the sweep's selection seed, so a run stops on the checkpoint
    #: the sweep would pick and the report seeds stay unseen.
    seed: int | None = None
    margin_cm: float = 5.0
    window_s: float = 10.0
    #: Further start seeds a checkpoint must also pass before it counts as a hit (checked only
    #: once it passes the selection seed). The first checkpoint to pass one seed is often one
    #: that only just passes: on one H200 (2026-12-17) two of three such picks failed the
    #: unseen report seeds. Must differ from the selection seed and from the report seeds,
    #: which stay unseen.
    confirm_seeds: tuple[int, ...] = ()

    def resolved_seed(self) -> int:
        if self.seed is not None:
            return int(self.seed)
        from scorpion_mjx.evaluation.selection import SELECT_SEED

        return SELECT_SEED

    def __post_init__(self) -> None:
        if not 0 < self.criterion <= self.runs:
            raise ValueError(f"criterion {self.criterion} must be in 1..runs ({self.runs})")
        if self.steps <= 0:
            raise ValueError(f"steps must be positive, got {self.steps}")
        from scorpion_mjx.evaluation.selection import REPORT_SEEDS

        seeds = [int(s) for s in self.confirm_seeds]
        bad = sorted({s for s in seeds if s in REPORT_SEEDS or s == self.resolved_seed()})
        if bad:
            raise ValueError(
                f"confirm seeds {bad} must differ from the selection seed "
                f"({self.resolved_seed()}) and the report seeds {tuple(REPORT_SEEDS)}, which "
                "must stay unseen"
            )
        if len(set(seeds)) != len(seeds):
            raise ValueError(f"confirm seeds repeat: {seeds}")


def default_workers() -> int:
    """Half the usable cores (at most 8; the rest keep feeding the accelerator), at least 1."""
    from scorpion_mjx.evaluation.mujoco_engine import usable_cores

    return max(1, min(8, usable_cores() // 2))


class CriterionWatcher:
    """Checks checkpoints against the paper's criterion in background worker processes.

    ``to_policy(params, step)`` turns Brax's parameter tuple into a ``scorpion_mjx.policy.Policy``
    (the run's exporter, so the check sees exactly the file the run would ship). ``offer`` is
    cheap and never blocks on a check; results land in ``RUN_DIR/criterion/criterion.json``.
    """

    def __init__(
        self,
        run_dir: str | os.PathLike,
        task_config: Any,
        to_policy: Callable[[Any, int], Any],
        *,
        spec: CriterionSpec | None = None,
        model_path: str | os.PathLike | None = None,
        workers: int | None = None,
        log: Callable[[str], None] = print,
    ) -> None:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        self.spec = spec or CriterionSpec()
        self.seed = self.spec.resolved_seed()
        self.task_config = task_config
        self.model_path = model_path
        self.workers = int(workers) if workers else default_workers()
        self.dir = Path(run_dir) / CRITERION_SUBDIR
        self.dir.mkdir(parents=True, exist_ok=True)
        self._to_policy = to_policy
        self._log = log
        self._cv = threading.Condition()
        self._pending: tuple[int, Any, float] | None = None
        self._closing = False
        self._busy = False
        self.results: list[dict[str, Any]] = []
        self.skipped: list[int] = []
        self.hit: dict[str, Any] | None = None
        self.error: str | None = None
        from scorpion_mjx.evaluation.selection import sweep_protocol

        #: The sweep's protocol record, so ``sweep`` reuses these checks instead of redoing them.
        self.protocol = sweep_protocol(self.spec.runs, self.spec.steps, self.seed, model_path)
        # spawn, not fork: this process holds JAX / XLA (and maybe CUDA) threads.
        self._pool = ProcessPoolExecutor(
            max_workers=self.workers, mp_context=multiprocessing.get_context("spawn")
        )
        self._thread = threading.Thread(target=self._loop, name="criterion-check", daemon=True)
        self._thread.start()

    # -- called from the training loop ---------------------------------------------------
    def offer(self, step: int, params: Any, process_s: float | None = None) -> None:
        """Queue checkpoint ``step`` for a check, replacing a queued one not yet started."""
        process_s = process_age_s() if process_s is None else process_s
        with self._cv:
            if self._closing or self.error is not None:
                return
            if self._pending is not None:
                self.skipped.append(self._pending[0])
            self._pending = (int(step), params, float(process_s))
            self._cv.notify_all()

    def wait_idle(self, timeout: float | None = None) -> bool:
        """Block until no check is queued or running; False on timeout."""
        deadline = None if timeout is None else time.monotonic() + timeout
        with self._cv:
            while self._pending is not None or self._busy:
                left = None if deadline is None else deadline - time.monotonic()
                if left is not None and left <= 0:
                    return False
                self._cv.wait(left)
        return True

    def close(self, wait: bool = False) -> None:
        """Stop checking; ``wait=True`` lets a queued and a running check finish first."""
        if wait:
            self.wait_idle()
        with self._cv:
            self._closing = True
            self._pending = None
            self._cv.notify_all()
        # queued runs are cancelled; the few running ones (one start each) finish
        self._pool.shutdown(wait=True, cancel_futures=True)
        self._thread.join(timeout=None if wait else 5.0)

    # -- the background thread -----------------------------------------------------------
    def _loop(self) -> None:
        while True:
            with self._cv:
                while self._pending is None and not self._closing:
                    self._cv.wait()
                if self._closing:
                    return
                step, params, process_s = self._pending
                self._pending = None
                self._busy = True
            try:
                self._check(step, params, process_s)
            except Exception:  # noqa: BLE001 - a broken check must not take the run down
                if self._closing:
                    # close() shut the pool under a running check (the run ended, e.g. at
                    # the criterion): its next submission fails; that is no broken check
                    self._log(f"[criterion] step {step:,}: check cut short by the run's end")
                    return
                self.error = traceback.format_exc()
                self._log("criterion check failed; training goes on without it:\n" + self.error)
            finally:
                with self._cv:
                    self._busy = False
                    self._cv.notify_all()
            if self.error is not None:
                return

    def _check(self, step: int, params: Any, process_s: float) -> None:
        from scorpion_mjx.evaluation import protocols
        from scorpion_mjx.evaluation.selection import summarize_report

        t0 = time.monotonic()
        policy = self._to_policy(params, step)
        path = self.dir / f"policy_{step:012d}.npz"
        policy.save(path)
        spec = self.spec

        def run(seed: int) -> dict[str, Any]:
            result, _ = protocols.random_starts(
                "mujoco",
                self.model_path,
                self.task_config,
                policy,
                runs=spec.runs,
                steps=spec.steps,
                seed=seed,
                margin_cm=spec.margin_cm,
                window_s=spec.window_s,
                progress=False,
                workers=self.workers,
                executor=self._pool,
            )
            return result

        def counts(result: dict[str, Any]) -> dict[str, Any]:
            return {
                "converged": int(result["converged"]),
                "runs": int(result["runs"]),
                "mean_final_error_cm": result["mean_final_error_cm"],
                "invalid_physics_runs": int(result["invalid_physics_runs"]),
            }

        result = run(self.seed)
        met = int(result["converged"]) >= spec.criterion
        confirm = []
        for seed in spec.confirm_seeds if met else ():
            confirm.append({"seed": int(seed), **counts(run(int(seed)))})
            if confirm[-1]["converged"] < spec.criterion:
                met = False
                break
        entry = {
            "step": step,
            "process_s": process_s,
            **counts(result),
            "confirm": confirm,
            "met": met,
            "check_s": time.monotonic() - t0,
            "checked_at_process_s": process_age_s(),
            "policy": str(path),
            "select": summarize_report(result),
        }
        with self._cv:
            self.results.append(entry)
            if met and (self.hit is None or step < self.hit["step"]):
                self.hit = dict(entry)
        self._write()
        self._log(
            f"[criterion] step {step:,}: {entry['converged']}/{entry['runs']} converged on seed "
            f"{self.seed}"
            + "".join(f", {c['converged']}/{entry['runs']} on seed {c['seed']}" for c in confirm)
            + f" (C MuJoCo, {entry['check_s']:.1f}s)"
            + ("  <- criterion met" if met else "")
        )

    def summary(self) -> dict[str, Any]:
        with self._cv:
            return {
                "spec": {**asdict(self.spec), "seed": self.seed},
                "protocol": self.protocol,
                "workers": self.workers,
                "hit": self.hit,
                "checks": list(self.results),
                "skipped_steps": list(self.skipped),
                "error": self.error,
            }

    def _write(self) -> None:
        tmp = self.dir / (RESULTS_NAME + ".tmp")
        tmp.write_text(json.dumps(self.summary(), indent=2, default=float))
        tmp.replace(self.dir / RESULTS_NAME)


def load_results(run_dir: str | os.PathLike) -> dict[str, Any] | None:
    """A run's criterion checks (``criterion/criterion.json``), or None if it made none."""
    path = Path(run_dir) / CRITERION_SUBDIR / RESULTS_NAME
    if not path.is_file():
        return None
    return json.loads(path.read_text())
