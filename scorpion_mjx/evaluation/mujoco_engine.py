"""The C MuJoCo evaluation engine (``--engine mujoco``): each run stepped by a ``ReplayEnv``.

Runs are spread over ``spawn``-ed worker processes when the job is large enough; every run is
stepped start to end by one ``ReplayEnv``, so the result does not depend on the worker count.
"""

from __future__ import annotations

import os
from concurrent.futures import Executor
from typing import Any

import numpy as np

from scorpion_mjx import task
from scorpion_mjx.evaluation.rollout import Controller, Rollout, sample_targets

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


#: Engines that step each run through a ``ReplayEnv`` (C MuJoCo, or PyBullet behind it).
STEPPED_ENGINES: tuple[str, ...] = ("mujoco", "pybullet")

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
    executor: Executor | None = None,
    scenario: Any = None,
    engine: str = "mujoco",
    bullet_settings: Any = None,
) -> Rollout:
    """Run every start in C MuJoCo (``ReplayEnv``; or PyBullet, ``engine="pybullet"``),
    spread over ``workers`` processes, in the world of ``scenario`` (None: nominal).

    Every run is stepped start to end by one env (``mj_step`` with its warm start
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

    t0 = time.perf_counter()
    n, steps = len(starts_xy_cm), len(targets_cm)
    workers = default_workers(n, steps) if workers is None else max(1, min(int(workers), n))
    if executor is not None:
        workers = max(workers, 2)  # the caller's pool decides how many run at once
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

    def run_args(i: int) -> tuple:
        """_replay_run's arguments for start ``i`` (the same in-process and in a worker)."""
        return (
            model_path,
            cfg,
            controller,
            starts_xy_cm[i],
            float(starts_yaw[i]),
            targets_cm,
            engine,
            scenario,
            bullet_settings,
        )

    def store(i: int, result: tuple) -> None:
        xy[i], yaw[i], dist[i], term[i], stats[i] = result
        bar.update()

    try:
        if workers == 1:
            for i in range(n):
                store(i, _replay_run(*run_args(i)))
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
                futures = {pool.submit(_replay_run, *run_args(i)): i for i in range(n)}
                for f in as_completed(futures):
                    store(futures[f], f.result())
    finally:
        bar.close()
        if engine != "mujoco":
            clear_env_cache()  # PyBullet clients: do not keep them past this call
    t = np.arange(steps + 1) * cfg.control_dt
    timing = {"simulate_s": time.perf_counter() - t0, "compile_s": 0.0, "workers": workers}
    return Rollout(t, xy, yaw, dist, sample_targets(targets_cm), term, timing, stats)
