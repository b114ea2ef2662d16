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
from typing import Any

import numpy as np

from scorpion_mjx import task
from scorpion_mjx.evaluation import metrics

PROTOCOLS: tuple[str, ...] = ("random-starts", "waypoint-shift")
ENGINES: tuple[str, ...] = ("mujoco", "mjx", "pybullet")
#: Engines that step each run through a ``ReplayEnv`` (C MuJoCo, or PyBullet behind it).
STEPPED_ENGINES: tuple[str, ...] = ("mujoco", "pybullet")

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
    #: Per run, what the engine measures beyond the task (PyBullet: loop gaps); may be empty.
    run_stats: list[dict[str, Any]] = dataclasses.field(default_factory=list)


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


def make_replay_env(
    engine: str,
    model_path: Any,
    cfg: task.TaskConfig,
    scenario: Any = None,
    bullet_settings: Any = None,
) -> Any:
    """The stepped env of ``engine``: a ``ReplayEnv`` (C MuJoCo) or a ``BulletReplayEnv``."""
    if engine == "mujoco":
        from scorpion_mjx.replay import ReplayEnv

        return ReplayEnv(model_path, cfg, scenario=scenario)
    if engine == "pybullet":
        from scorpion_mjx.evaluation.bullet_replay import BulletReplayEnv

        return BulletReplayEnv(model_path, cfg, scenario=scenario, settings=bullet_settings)
    raise ValueError(f"engine {engine!r} is not stepped run by run; expected {STEPPED_ENGINES}")


def clear_env_cache() -> None:
    """Close and forget the envs this process cached (PyBullet clients are a finite resource)."""
    for env in _WORKER_ENVS.values():
        close = getattr(env, "close", None)
        if close is not None:
            close()
    _WORKER_ENVS.clear()


def _replay_run(
    model_path: Any,
    cfg: task.TaskConfig,
    controller: Controller,
    start_xy_cm: np.ndarray,
    start_yaw: float,
    targets_cm: np.ndarray,
    engine: str = "mujoco",
    scenario: Any = None,
    bullet_settings: Any = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int | None, dict[str, Any]]:
    """One run; the env is cached per process (engine, model, task, scenario, settings)."""
    key = (engine, str(model_path), cfg, scenario, bullet_settings)
    env = _WORKER_ENVS.get(key)
    if env is None:
        env = _WORKER_ENVS[key] = make_replay_env(
            engine, model_path, cfg, scenario, bullet_settings
        )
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
    stats = env.loop_gap_stats() if hasattr(env, "loop_gap_stats") else {}
    return xy, yaw, dist, term, stats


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
    scenario: Any = None,
    engine: str = "mujoco",
    bullet_settings: Any = None,
) -> Rollout:
    """Run every start in C MuJoCo (``ReplayEnv``; or PyBullet, ``engine="pybullet"``),
    spread over ``workers`` processes, in the world of ``scenario`` (None: nominal).

    Every run is stepped start to end by one env (``mj_step`` with its warm start kept), so
    the result does not depend on ``workers``. With ``workers > 1`` the controller
    is pickled to ``spawn``-ed processes (a ``Policy`` or ``HeadingController`` can be) and
    must be stateless; a controller that cannot be pickled runs in this process.
    """
    import pickle
    import time

    from tqdm import tqdm

    t0 = time.perf_counter()
    n, steps = len(starts_xy_cm), len(targets_cm)
    workers = default_workers(n, steps) if workers is None else max(1, min(int(workers), n))
    # A bad model or scenario fails here, not in a worker.
    probe = make_replay_env(engine, model_path, cfg, scenario, bullet_settings)
    getattr(probe, "close", lambda: None)()
    if workers > 1:
        try:
            pickle.dumps(controller)
        except Exception:  # noqa: BLE001 - e.g. a closure: run it here instead
            workers = 1
    xy = np.full((n, steps + 1, 2), np.nan)
    yaw = np.full((n, steps + 1), np.nan)
    dist = np.full((n, steps + 1), np.nan)
    term: list[int | None] = [None] * n
    stats: list[dict[str, Any]] = [{} for _ in range(n)]
    bar = tqdm(total=n, desc=desc, disable=not progress, unit="run", leave=False)
    extra = (engine, scenario, bullet_settings)

    def store(i: int, result: tuple) -> None:
        xy[i], yaw[i], dist[i], term[i], stats[i] = result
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
                        *extra,
                    ),
                )
        else:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor, as_completed

            # spawn, not fork: the parent may hold JAX / XLA threads (training calls this).
            ctx = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
                futures = {
                    pool.submit(
                        _replay_run,
                        model_path,
                        cfg,
                        controller,
                        starts_xy_cm[i],
                        float(starts_yaw[i]),
                        targets_cm,
                        *extra,
                    ): i
                    for i in range(n)
                }
                for f in as_completed(futures):
                    store(futures[f], f.result())
    finally:
        bar.close()
        if engine != "mujoco":
            clear_env_cache()  # PyBullet clients: do not keep them past this call
    t = np.arange(steps + 1) * cfg.control_dt
    timing = {"simulate_s": time.perf_counter() - t0, "compile_s": 0.0, "workers": workers}
    return Rollout(t, xy, yaw, dist, sample_targets(targets_cm), term, timing, stats)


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
    scenario: Any = None,
    bullet_settings: Any = None,
) -> Rollout:
    """Every start in ``engine`` under ``scenario`` (a ``scorpion_mjx.scenarios`` scenario;
    None: the nominal world). ``bullet_settings``: PyBullet's solver settings."""
    if engine in STEPPED_ENGINES:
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
            scenario=scenario,
            engine=engine,
            bullet_settings=bullet_settings,
        )
    if engine == "mjx":
        from scorpion_mjx.evaluation.mjx_engine import simulate_mjx

        return simulate_mjx(
            model_path,
            cfg,
            controller,
            starts_xy_cm,
            starts_yaw,
            targets_cm,
            progress,
            desc,
            scenario=scenario,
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
    scenario: Any = None,
    bullet_settings: Any = None,
) -> tuple[dict[str, Any], Rollout]:
    """The paper's failure-rate protocol. Returns (result dict, rollout)."""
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
        scenario=scenario,
        bullet_settings=bullet_settings,
    )
    rows = _rows(roll, xy0, yaw0)
    for row, d, xy in zip(rows, roll.dist_cm, roll.xy_cm, strict=True):
        row.update(metrics.run_metrics(d, cfg.control_dt, margin_cm, window_s))
        last = np.flatnonzero(np.isfinite(xy[:, 0]))[-1]
        row["final_x_cm"], row["final_y_cm"] = float(xy[last, 0]), float(xy[last, 1])
    for row, extra in zip(rows, roll.run_stats, strict=False):
        row.update(extra)
    result = {
        "protocol": "random-starts",
        "steps": steps,
        "seed": seed,
        "margin_cm": margin_cm,
        "window_s": window_s,
        "target_cm": list(map(float, target_cm)),
        **metrics.summarize(rows),
        **_gap_summary(rows),
        "per_run": rows,
    }
    return result, roll


def _gap_summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Loop gaps over all runs (PyBullet), or nothing where the engine reports none."""
    worst = [r["loop_gap_max_mm"] for r in rows if r.get("loop_gap_max_mm") is not None]
    mean = [r["loop_gap_mean_mm"] for r in rows if r.get("loop_gap_mean_mm") is not None]
    if not worst:
        return {}
    return {"loop_gap_max_mm": float(max(worst)), "loop_gap_mean_mm": float(np.mean(mean))}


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
    scenario: Any = None,
    bullet_settings: Any = None,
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
        scenario=scenario,
        bullet_settings=bullet_settings,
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
