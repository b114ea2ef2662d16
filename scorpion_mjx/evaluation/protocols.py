"""Evaluation protocols of the paper (Section IV), run by either engine.

* ``random-starts``: N runs (25) of 1000 control steps from starts uniform over the arena with
  random yaw, tracking the origin; a run converges when it stays within the margin over the
  last 10 s.
* ``waypoint-shift``: one run, target (-50, -50) cm for 200 s, then (0, 0) for 200 s.

Starts are drawn once in NumPy (``task.start_pose`` with uniforms from
``numpy.random.default_rng(seed)``) and fed to whichever engine runs them, so the same seed gives
the same starts in C MuJoCo and in MJX. The engines live in ``mujoco_engine`` and
``mjx_engine``; what they return, in ``rollout``.
"""

from __future__ import annotations

import os
from concurrent.futures import Executor
from typing import Any

import numpy as np

from scorpion_mjx import task
from scorpion_mjx.evaluation import metrics
from scorpion_mjx.evaluation.mujoco_engine import STEPPED_ENGINES, simulate_mujoco
from scorpion_mjx.evaluation.rollout import Controller, Rollout

PROTOCOLS: tuple[str, ...] = ("random-starts", "waypoint-shift")
ENGINES: tuple[str, ...] = ("mujoco", "mjx", "pybullet")


def draw_starts(runs: int, seed: int, cfg: task.TaskConfig) -> tuple[np.ndarray, np.ndarray]:
    """``runs`` starts from the task's distribution: (xy_cm (runs, 2), yaw (runs,))."""
    rng = np.random.default_rng(seed)
    xy, yaw = task.start_pose(rng.uniform(size=(runs, 3)), cfg, np)
    return np.asarray(xy, dtype=np.float64), np.asarray(yaw, dtype=np.float64)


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
    scenario: Any = None,
    bullet_settings: Any = None,
) -> Rollout:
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
            executor,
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
    margin_cm: float = metrics.MARGIN_CM,
    window_s: float = metrics.WINDOW_S,
    target_cm: tuple[float, float] = (0.0, 0.0),
    progress: bool = True,
    workers: int | None = None,
    executor: Executor | None = None,
    scenario: Any = None,
    bullet_settings: Any = None,
) -> tuple[dict[str, Any], Rollout]:
    """The paper's failure-rate protocol. Returns (result dict, rollout).

    ``executor``: a process pool to run the C MuJoCo starts in (see ``simulate_mujoco``);
    ``scenario``: the world the runs happen in (``scorpion_mjx.scenarios``; None: nominal);
    ``bullet_settings``: PyBullet's solver (``engine="pybullet"``)."""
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
    margin_cm: float = metrics.MARGIN_CM,
    window_s: float = metrics.WINDOW_S,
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
