"""The evaluation protocols batched in MJX (``--engine mjx``).

All runs step at once through the project's MJX environment (``scorpion_mjx.envs``:
``reset_to`` / ``set_target`` / ``step`` under ``jit(vmap(...))``), so evaluation runs the same
physics and task code as training. The controller is called on the host on the whole batch of
observations. The starts are drawn once in NumPy and fed to both engines.

JAX on a 2-core CPU can deadlock in batched LAPACK calls (see DESIGN.md); ``NPROC=1`` is set
before JAX is first imported to avoid that.
"""

from __future__ import annotations

import os
import sys

if "jax" not in sys.modules:
    os.environ.setdefault("NPROC", "1")

from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

from scorpion_mjx import task  # noqa: E402
from scorpion_mjx.evaluation.rollout import Controller, Rollout, sample_targets  # noqa: E402


def simulate_mjx(
    model_path: Any,
    cfg: task.TaskConfig,
    controller: Controller,
    starts_xy_cm: np.ndarray,
    starts_yaw: np.ndarray,
    targets_cm: np.ndarray,
    progress: bool = True,
    desc: str = "runs",
    scenario: Any = None,
) -> Rollout:
    """Run all starts at once in MJX; same outputs as ``mujoco_engine.simulate_mujoco``.

    Uses the project's MJX environment (``scorpion_mjx.envs.make_env(backend="mjx")``:
    ``reset_to``, ``set_target``, ``step`` under ``jit(vmap(...))``), so evaluation steps the
    same physics and task code as training.
    """
    from scorpion_mjx.envs import make_env

    return _simulate_env(
        make_env,
        model_path,
        cfg,
        controller,
        starts_xy_cm,
        starts_yaw,
        targets_cm,
        progress,
        desc,
        scenario,
    )


class _Recorder:
    def __init__(self, n: int, steps: int, cfg: task.TaskConfig, qadr: int) -> None:
        self.xy = np.full((n, steps + 1, 2), np.nan)
        self.yaw = np.full((n, steps + 1), np.nan)
        self.dist = np.full((n, steps + 1), np.nan)
        self.term: list[int | None] = [None] * n
        self.alive = np.ones(n, dtype=bool)
        self.a = qadr

    def record(self, k: int, qp: np.ndarray, target: np.ndarray, invalid: np.ndarray) -> None:
        a = self.a
        for i in np.flatnonzero(self.alive & invalid):
            self.term[i] = k
        self.alive &= ~invalid
        rows = self.alive
        pos, quat = qp[rows, a : a + 3], qp[rows, a + 3 : a + 7]
        self.xy[rows, k] = pos[:, :2] * 100.0
        self.yaw[rows, k] = task.quat_to_rpy(quat, np)[:, 2]
        self.dist[rows, k] = task.distance_cm(pos, target, np)

    def rollout(self, cfg, targets_cm, timing) -> Rollout:
        t = np.arange(len(targets_cm) + 1) * cfg.control_dt
        return Rollout(
            t, self.xy, self.yaw, self.dist, sample_targets(targets_cm), self.term, timing
        )


def _batched_controller(controller: Controller, obs: np.ndarray) -> np.ndarray:
    n = obs.shape[0]
    act = np.asarray(controller(obs), dtype=np.float64)
    if act.shape != (n, 3):  # a controller that takes one observation at a time
        act = np.stack([np.asarray(controller(o), dtype=np.float64) for o in obs])
    return act


def _simulate_env(
    make_env,
    model_path,
    cfg,
    controller,
    starts_xy_cm,
    starts_yaw,
    targets_cm,
    progress,
    desc,
    scenario=None,
) -> Rollout:
    import time

    import jax
    import jax.numpy as jnp
    from tqdm import tqdm

    t0 = time.perf_counter()
    env = make_env(backend="mjx", task=cfg, model_path=model_path, scenario=scenario)
    n, steps = len(starts_xy_cm), len(targets_cm)
    reset = jax.jit(jax.vmap(lambda xy, yaw, tgt: env.reset_to(xy, yaw, tgt)))
    step = jax.jit(jax.vmap(env.step))
    set_target = jax.jit(jax.vmap(env.set_target))
    dtype = jnp.zeros(()).dtype
    state = reset(
        jnp.asarray(starts_xy_cm, dtype),
        jnp.asarray(starts_yaw, dtype),
        jnp.asarray(np.tile(targets_cm[0], (n, 1)), dtype),
    )
    tc = time.perf_counter()
    jax.block_until_ready(step(state, jnp.zeros((n, cfg.action_size), dtype)))
    compile_s = time.perf_counter() - tc
    t_run = time.perf_counter()
    rec = _Recorder(n, steps, cfg, env._qadr)
    rec.record(
        0, np.asarray(state.pipeline_state.qpos, np.float64), targets_cm[0], np.zeros(n, dtype=bool)
    )
    for k in tqdm(range(steps), desc=f"{desc} (mjx x{n})", disable=not progress, leave=False):
        if k and not np.array_equal(targets_cm[k], targets_cm[k - 1]):
            state = set_target(state, jnp.asarray(np.tile(targets_cm[k], (n, 1)), dtype))
        obs = np.asarray(state.obs, dtype=np.float64)
        state = step(state, jnp.asarray(_batched_controller(controller, obs), dtype))
        invalid = np.asarray(state.metrics["invalid"]) > 0
        rec.record(k + 1, np.asarray(state.pipeline_state.qpos, np.float64), targets_cm[k], invalid)
        if not rec.alive.any():
            break
    now = time.perf_counter()
    timing = {
        "simulate_s": now - t0,
        "compile_s": compile_s,
        "run_s": now - t_run,
        "mjx_stepper": "scorpion_mjx.envs",
    }
    return rec.rollout(cfg, targets_cm, timing)
