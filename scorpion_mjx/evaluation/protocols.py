"""Evaluation protocols of the paper (Section IV) and the C MuJoCo engine that runs them.

* ``random-starts``: N runs (25) of 1000 control steps from starts uniform over the arena with
  random yaw, tracking the origin; a run converges when it stays within the margin over the
  last 10 s.
* ``waypoint-shift``: one run, target (-50, -50) cm for 200 s, then (0, 0) for 200 s.

Starts are drawn once in NumPy (``task.start_pose`` with uniforms from
``numpy.random.default_rng(seed)``) and fed to whichever engine runs them, so the same seed gives
the same starts in C MuJoCo and in MJX.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable
from concurrent.futures import Executor
from typing import Any

import numpy as np

from scorpion_mjx import task
from scorpion_mjx.evaluation import metrics

PROTOCOLS: tuple[str, ...] = ("random-starts", "waypoint-shift")
ENGINES: tuple[str, ...] = ("mujoco", "mjx")

Controller = Callable[[np.ndarray], np.ndarray]


@dataclasses.dataclass
class Rollout:
    """Recorded traces of a batch of runs; sample 0 is the start, sample k follows step k.

    Samples after an invalid-physics termination are NaN.
    """

    t_s: np.ndarray  # (T+1,)
    xy_cm: np.ndarray  # (n, T+1, 2)
    yaw: np.ndarray  # (n, T+1)
    dist_cm: np.ndarray  # (n, T+1)
    target_cm: np.ndarray  # (T+1, 2): the target each sample is measured against
    terminated_step: list[int | None]
    timing: dict[str, float] = dataclasses.field(default_factory=dict)


def draw_starts(runs: int, seed: int, cfg: task.TaskConfig) -> tuple[np.ndarray, np.ndarray]:
    """``runs`` starts from the task's distribution: (xy_cm (runs, 2), yaw (runs,))."""
    rng = np.random.default_rng(seed)
    xy, yaw = task.start_pose(rng.uniform(size=(runs, 3)), cfg, np)
    return np.asarray(xy, dtype=np.float64), np.asarray(yaw, dtype=np.float64)


def sample_targets(targets: np.ndarray) -> np.ndarray:
    """Target per recorded sample, from the target per control step (T, 2)."""
    return np.concatenate([targets[:1], targets], axis=0)


#: Below this many control steps in all, one process does everything (no pool start-up).
PARALLEL_MIN_STEPS = 5000


def usable_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def default_workers(runs: int, steps: int = PARALLEL_MIN_STEPS) -> int:
    """Worker processes for the C MuJoCo engine: one per usable CPU core, or 1 for small jobs.

    Processes, not threads: the MuJoCo bindings hold the GIL in ``mj_step`` (two threads
    stepping two ``MjData`` measured 1.00 CPU-seconds per wall-second here).
    """
    if runs * steps < PARALLEL_MIN_STEPS:
        return 1
    return max(1, min(runs, usable_cores()))


_WORKER_ENVS: dict[Any, Any] = {}


def _replay_run(
    model_path: Any,
    cfg: task.TaskConfig,
    controller: Controller,
    start_xy_cm: np.ndarray,
    start_yaw: float,
    targets_cm: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int | None]:
    """One run in C MuJoCo; the ``ReplayEnv`` is cached per process (model, task)."""
    from scorpion_mjx.replay import ReplayEnv

    key = (str(model_path), cfg)
    env = _WORKER_ENVS.get(key)
    if env is None:
        env = _WORKER_ENVS[key] = ReplayEnv(model_path, cfg)
    steps = len(targets_cm)
    xy = np.full((steps + 1, 2), np.nan)
    yaw = np.full(steps + 1, np.nan)
    dist = np.full(steps + 1, np.nan)
    term = None
    obs = env.reset(start_xy_cm=start_xy_cm, yaw=float(start_yaw), target_cm=targets_cm[0])
    xy[0], yaw[0], dist[0] = env.base_xy_cm, env.yaw, env.distance_cm()
    for k in range(steps):
        if k and not np.array_equal(targets_cm[k], targets_cm[k - 1]):
            env.set_target(targets_cm[k])
            obs = env.observation()
        obs, _, terminated, info = env.step(controller(obs))
        if terminated:
            term = k + 1
            break
        xy[k + 1], yaw[k + 1], dist[k + 1] = info["xy_cm"], info["yaw"], info["distance_cm"]
    return xy, yaw, dist, term


def simulate_mujoco(
    model_path: str | os.PathLike | None,
    cfg: task.TaskConfig,
    controller: Controller,
    starts_xy_cm: np.ndarray,
    starts_yaw: np.ndarray,
    targets_cm: np.ndarray,
    progress: bool = True,
    desc: str = "runs",
    workers: int | None = None,
    executor: Executor | None = None,
) -> Rollout:
    """Run every start in C MuJoCo (``ReplayEnv``), spread over ``workers`` processes.

    Every run is stepped start to end by one ``ReplayEnv`` (``mj_step`` with its warm start
    kept), so the result does not depend on ``workers``. With ``workers > 1`` the controller
    is pickled to ``spawn``-ed processes (a ``Policy`` or ``HeadingController`` can be) and
    must be stateless; a controller that cannot be pickled runs in this process.

    ``executor``: a process pool of the caller's to run the starts in, instead of one started
    (and stopped) for this call: a caller that evaluates many policies, as training's
    criterion check does, pays the workers' start-up and model loading once.
    """
    import pickle
    import time

    from tqdm import tqdm

    from scorpion_mjx.replay import ReplayEnv

    t0 = time.perf_counter()
    n, steps = len(starts_xy_cm), len(targets_cm)
    workers = default_workers(n, steps) if workers is None else max(1, min(int(workers), n))
    if executor is not None:
        workers = max(workers, 2)  # the caller's pool decides how many run at once
    ReplayEnv(model_path, cfg)  # a bad model fails here, not in a worker
    if workers > 1:
        try:
            pickle.dumps(controller)
        except Exception:  # noqa: BLE001 - e.g. a closure: run it here instead
            workers = 1
    xy = np.full((n, steps + 1, 2), np.nan)
    yaw = np.full((n, steps + 1), np.nan)
    dist = np.full((n, steps + 1), np.nan)
    term: list[int | None] = [None] * n
    bar = tqdm(total=n, desc=desc, disable=not progress, unit="run", leave=False)

    def store(i: int, result: tuple) -> None:
        xy[i], yaw[i], dist[i], term[i] = result
        bar.update()

    try:
        if workers == 1:
            for i in range(n):
                store(
                    i,
                    _replay_run(
                        model_path,
                        cfg,
                        controller,
                        starts_xy_cm[i],
                        float(starts_yaw[i]),
                        targets_cm,
                    ),
                )
        else:
            import contextlib
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor, as_completed

            if executor is None:
                # spawn, not fork: the parent may hold JAX / XLA threads (training calls this).
                ctx = multiprocessing.get_context("spawn")
                pool_cm = ProcessPoolExecutor(max_workers=workers, mp_context=ctx)
            else:
                pool_cm = contextlib.nullcontext(executor)
            with pool_cm as pool:
                futures = {
                    pool.submit(
                        _replay_run,
                        model_path,
                        cfg,
                        controller,
                        starts_xy_cm[i],
                        float(starts_yaw[i]),
                        targets_cm,
                    ): i
                    for i in range(n)
                }
                for f in as_completed(futures):
                    store(futures[f], f.result())
    finally:
        bar.close()
    t = np.arange(steps + 1) * cfg.control_dt
    timing = {"simulate_s": time.perf_counter() - t0, "compile_s": 0.0, "workers": workers}
    return Rollout(t, xy, yaw, dist, sample_targets(targets_cm), term, timing)


def simulate(
    engine: str,
    model_path: str | os.PathLike | None,
    cfg: task.TaskConfig,
    controller: Controller,
    starts_xy_cm: np.ndarray,
    starts_yaw: np.ndarray,
    targets_cm: np.ndarray,
    progress: bool = True,
    desc: str = "runs",
    workers: int | None = None,
    executor: Executor | None = None,
) -> Rollout:
    if engine == "mujoco":
        return simulate_mujoco(
            model_path,
            cfg,
            controller,
            starts_xy_cm,
            starts_yaw,
            targets_cm,
            progress,
            desc,
            workers,
            executor,
        )
    if engine == "mjx":
        from scorpion_mjx.evaluation.mjx_engine import simulate_mjx

        return simulate_mjx(
            model_path, cfg, controller, starts_xy_cm, starts_yaw, targets_cm, progress, desc
        )
    raise ValueError(f"unknown engine {engine!r}; expected one of {ENGINES}")


def _rows(rollout: Rollout, starts_xy: np.ndarray, starts_yaw: np.ndarray) -> list[dict]:
    rows = []
    for i in range(len(starts_xy)):
        rows.append(
            {
                "run": i,
                "start_x_cm": float(starts_xy[i, 0]),
                "start_y_cm": float(starts_xy[i, 1]),
                "start_yaw_rad": float(starts_yaw[i]),
                "terminated_step": rollout.terminated_step[i],
            }
        )
    return rows


def random_starts(
    engine: str,
    model_path: str | os.PathLike | None,
    cfg: task.TaskConfig,
    controller: Controller,
    runs: int = 25,
    steps: int = 1000,
    seed: int = 0,
    margin_cm: float = 5.0,
    window_s: float = 10.0,
    target_cm: tuple[float, float] = (0.0, 0.0),
    progress: bool = True,
    workers: int | None = None,
    executor: Executor | None = None,
) -> tuple[dict[str, Any], Rollout]:
    """The paper's failure-rate protocol. Returns (result dict, rollout).

    ``executor``: a process pool to run the C MuJoCo starts in (see ``simulate_mujoco``)."""
    xy0, yaw0 = draw_starts(runs, seed, cfg)
    targets = np.tile(np.asarray(target_cm, dtype=np.float64), (steps, 1))
    roll = simulate(
        engine,
        model_path,
        cfg,
        controller,
        xy0,
        yaw0,
        targets,
        progress,
        "random-starts",
        workers,
        executor,
    )
    rows = _rows(roll, xy0, yaw0)
    for row, d, xy in zip(rows, roll.dist_cm, roll.xy_cm, strict=True):
        row.update(metrics.run_metrics(d, cfg.control_dt, margin_cm, window_s))
        last = np.flatnonzero(np.isfinite(xy[:, 0]))[-1]
        row["final_x_cm"], row["final_y_cm"] = float(xy[last, 0]), float(xy[last, 1])
    result = {
        "protocol": "random-starts",
        "steps": steps,
        "seed": seed,
        "margin_cm": margin_cm,
        "window_s": window_s,
        "target_cm": list(map(float, target_cm)),
        **metrics.summarize(rows),
        "per_run": rows,
    }
    return result, roll


def waypoint_shift(
    engine: str,
    model_path: str | os.PathLike | None,
    cfg: task.TaskConfig,
    controller: Controller,
    seed: int = 0,
    margin_cm: float = 5.0,
    window_s: float = 10.0,
    phases: tuple[tuple[tuple[float, float], float], ...] = (
        ((-50.0, -50.0), 200.0),
        ((0.0, 0.0), 200.0),
    ),
    start_xy_cm: tuple[float, float] = (0.0, 0.0),
    progress: bool = True,
    workers: int | None = None,
) -> tuple[dict[str, Any], Rollout]:
    """The paper's waypoint-shift run: one start at ``start_xy_cm`` with a seeded random yaw;
    the target is each phase's point for that phase's duration (s)."""
    _, yaw_draw = draw_starts(1, seed, cfg)
    xy0 = np.asarray([start_xy_cm], dtype=np.float64)
    targets_list, bounds, k = [], [], 0
    for point, duration in phases:
        n = int(round(duration / cfg.control_dt))
        targets_list.append(np.tile(np.asarray(point, dtype=np.float64), (n, 1)))
        bounds.append((k, k + n))
        k += n
    targets = np.concatenate(targets_list, axis=0)
    roll = simulate(
        engine,
        model_path,
        cfg,
        controller,
        xy0,
        yaw_draw,
        targets,
        progress,
        "waypoint-shift",
        workers,
    )
    phase_rows = []
    for (point, duration), (a, b) in zip(phases, bounds, strict=True):
        # Samples a..b: sample a is the state when this phase's target is set.
        m = metrics.run_metrics(roll.dist_cm[0, a + 1 : b + 1], cfg.control_dt, margin_cm, window_s)
        # time_to_margin counted from the phase start (the first sample is one step in).
        if m["time_to_margin_s"] is not None:
            m["time_to_margin_s"] += cfg.control_dt
        if m["settling_time_s"] is not None:
            m["settling_time_s"] += cfg.control_dt
        phase_rows.append(
            {
                "target_cm": list(map(float, point)),
                "start_s": a * cfg.control_dt,
                "duration_s": float(duration),
                **m,
            }
        )
    rows = _rows(roll, xy0, yaw_draw)
    rows[0]["phases"] = phase_rows
    final = phase_rows[-1]
    result = {
        "protocol": "waypoint-shift",
        "steps": int(len(targets)),
        "seed": seed,
        "margin_cm": margin_cm,
        "window_s": window_s,
        "runs": 1,
        "converged": int(all(p["converged"] for p in phase_rows)),
        "failure_rate": 0.0 if all(p["converged"] for p in phase_rows) else 1.0,
        "mean_final_error_cm": final["final_error_cm"],
        "phases": phase_rows,
        "per_run": rows,
    }
    return result, roll
