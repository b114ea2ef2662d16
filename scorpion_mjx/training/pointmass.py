"""A tiny pure-JAX Brax env for testing the training stack (not a robot model).

A point in the paper's arena that moves with velocity ``speed_m_s * action[:2]`` (world frame)
and never turns. It has the scorpion env's interface — observation size 5 (or 6, per
``TaskConfig.observation``), action size 3, metrics ``distance_cm``, ``reward``,
``speed_cm_s``, ``invalid``, ``nan_actions`` — and uses ``scorpion_mjx.task`` for the
observation, reward and start distribution, so PPO can learn it in seconds: the optimal policy
is "move against the observed position".
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from brax.envs.base import Env, State

from scorpion_mjx import task as T


class PointMassEnv(Env):
    def __init__(self, task: T.TaskConfig | None = None, speed_m_s: float = 0.3):
        self.task = task or T.TaskConfig()
        self.speed_m_s = float(speed_m_s)

    @property
    def observation_size(self) -> int:
        return self.task.observation_size

    @property
    def action_size(self) -> int:
        return self.task.action_size

    @property
    def backend(self) -> str:
        return "pointmass"

    def _obs(self, pos_m, yaw):
        quat = T.yaw_to_quat(yaw, jnp)
        # a point mass has no cranks: they read as still
        cranks = jnp.zeros(pos_m.shape[:-1] + (2,))
        return T.observation(pos_m, quat, jnp.zeros(2), self.task, jnp, crank_speed=cranks)

    def reset(self, rng: jax.Array) -> State:
        u = jax.random.uniform(rng, (3,))
        xy_cm, yaw = T.start_pose(u, self.task, jnp)
        pos = jnp.concatenate([xy_cm / 100.0, jnp.zeros(1)])
        pipeline_state = jnp.concatenate([pos, yaw[None]])
        zero = jnp.zeros(())
        metrics = {
            "distance_cm": T.distance_cm(pos, jnp.zeros(2), jnp),
            "reward": zero,
            "speed_cm_s": zero,
            "invalid": zero,
            "nan_actions": zero,
        }
        return State(pipeline_state, self._obs(pos, yaw), zero, zero, metrics, {})

    def step(self, state: State, action: jax.Array) -> State:
        clean, bad = T.sanitize_action(action, jnp)
        pos, yaw = state.pipeline_state[:3], state.pipeline_state[3]
        vel = jnp.concatenate([clean[:2] * self.speed_m_s, jnp.zeros(1)])
        pos = pos + vel * self.task.control_dt
        reward = T.reward(pos, jnp.zeros(2), self.task, jnp, action=clean)
        metrics = {
            "distance_cm": T.distance_cm(pos, jnp.zeros(2), jnp),
            "reward": reward,
            "speed_cm_s": jnp.linalg.norm(vel[:2]) * 100.0,
            "invalid": jnp.zeros(()),
            "nan_actions": bad.astype(jnp.float32),
        }
        return state.replace(
            pipeline_state=jnp.concatenate([pos, yaw[None]]),
            obs=self._obs(pos, yaw),
            reward=reward,
            done=jnp.zeros(()),
            metrics=metrics,
        )
