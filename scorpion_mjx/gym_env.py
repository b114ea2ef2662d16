"""Gymnasium environment of the paper's waypoint task, on the NumPy C MuJoCo replay.

``gymnasium.make("scorpion_mjx/ScorpionNav-v0")`` works after ``import scorpion_mjx`` (the id is
registered there when gymnasium is installed) and wraps :class:`ScorpionNavEnv` in a
``TimeLimit`` of ``TaskConfig.episode_steps`` (500) control steps: ``truncated`` marks the time
limit, ``terminated`` only invalid physics (NaN or a flipped body), whose step is charged the
worst-case remaining return (``task.termination_penalty``).

Observations are float32 (the convention of Stable-Baselines3 and CleanRL). ``info`` of every
step holds ``is_success``: the base is within the paper's convergence margin
(``evaluation.metrics.MARGIN_CM``, 5 cm) of the waypoint, so at an episode's last step it says
whether the final distance is inside the margin (what SB3's ``EvalCallback`` reports as the
success rate). An action must have the action space's shape; non-finite entries count as 0
(``info["bad_action_entries"]``, and one warning per env).

``render_mode="rgb_array"`` renders with ``mujoco.Renderer``; on a headless Linux without
``MUJOCO_GL`` the first working backend of EGL and OSMesa is chosen by itself
(``evaluation.video.make_renderer``), and where none works every ``render()`` raises the same
RuntimeError. See docs/gymnasium.md.
"""

from __future__ import annotations

import math
import os
import warnings
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from scorpion_mjx import task
from scorpion_mjx.evaluation.metrics import MARGIN_CM
from scorpion_mjx.replay import BASE_BODY, ReplayEnv

ENV_ID = "scorpion_mjx/ScorpionNav-v0"
#: Bound of the normalised position entries of the observation space.
POSITION_BOUND = 10.0
#: Bound of a crank-speed entry (speed / the full command's): 10 = 35 rad/s, past anything the
#: velocity servos reach (they track at most 3.5 rad/s), so a valid state is always inside.
CRANK_BOUND = 10.0


#: What follows (position x, position y, roll, pitch) in each observation kind of
#: ``task.observation``: the yaw's own entries, with their bounds.
_YAW_ENTRIES = {
    "paper": [math.pi],
    "sincos_yaw": [1.0, 1.0],
    "body_frame": [1.0, 1.0],
    "heading_frame": [],
    "heading_frame_cranks": [CRANK_BOUND, CRANK_BOUND],
}


def _observation_bounds(cfg: task.TaskConfig) -> tuple[np.ndarray, np.ndarray]:
    """Bounds of each observation entry. Positions get +-10 (10 m from the target at the
    default scale): an episode starts <= 1.42 m away and cannot walk 8 m in 50 s. Angles and
    sin/cos have their natural ranges."""
    p = POSITION_BOUND
    high = np.array([p, p, math.pi, math.pi / 2, *_YAW_ENTRIES[cfg.observation]], np.float32)
    if high.shape != (cfg.observation_size,):  # a new kind in task.py needs its bounds here
        raise ValueError(f"no observation bounds for TaskConfig.observation={cfg.observation!r}")
    return -high, high


class ScorpionNavEnv(gym.Env):
    """Walk the scorpion to a waypoint: the paper's task (observation, action, reward).

    ``reset(seed=..., options=...)``: options may hold ``start_xy_cm``, ``yaw`` and
    ``target_cm`` (default: a random start from the task's distribution, target at the origin).
    ``scenario`` (a ``scorpion_mjx.scenarios.Scenario`` or its name) changes the world as in
    ``ReplayEnv``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        model_path: str | os.PathLike | None = None,
        task_config: task.TaskConfig | dict | None = None,
        render_mode: str | None = None,
        width: int = 480,
        height: int = 360,
        scenario: Any = None,
    ) -> None:
        if isinstance(task_config, dict):
            task_config = task.TaskConfig.from_dict(task_config)
        self.sim = ReplayEnv(model_path, task_config, scenario=scenario)
        self.cfg = self.sim.cfg
        self.metadata = dict(self.metadata, render_fps=int(round(1.0 / self.cfg.control_dt)))
        low, high = _observation_bounds(self.cfg)
        self.observation_space = spaces.Box(low=low, high=high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(self.cfg.action_size,), dtype=np.float32)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r}; supported: rgb_array")
        self.render_mode = render_mode
        self._size = (width, height)
        self._renderer = None
        self._camera = None
        self._warned_bad_action = False

    def _obs(self, obs: np.ndarray) -> np.ndarray:
        # Angles from arctan2/arcsin are within the bounds up to rounding; keep them inside.
        space = self.observation_space
        return np.clip(np.asarray(obs, dtype=np.float32), space.low, space.high)

    def _action(self, action: Any) -> np.ndarray:
        """``action`` as a float array of the action space's shape, or a ValueError saying so."""
        space = self.action_space
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise ValueError(
                f"action {action!r} is not numeric; expected an array in {space} "
                "(left motor, right motor, tail)"
            ) from exc
        if a.shape != space.shape:
            raise ValueError(
                f"action of shape {a.shape} does not fit the action space {space}: "
                f"expected shape {space.shape} (left motor, right motor, tail in [-1, 1])"
            )
        return a

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        options = dict(options or {})
        xy, yaw = options.pop("start_xy_cm", None), options.pop("yaw", None)
        target = options.pop("target_cm", (0.0, 0.0))
        if options:
            raise ValueError(f"unknown reset options {sorted(options)}")
        obs = self.sim.reset(seed=self.np_random, start_xy_cm=xy, yaw=yaw, target_cm=target)
        info = {
            "distance_cm": self.sim.distance_cm(),
            "xy_cm": self.sim.base_xy_cm,
            "yaw": self.sim.yaw,
            "target_cm": self.sim.target_cm.copy(),
        }
        return self._obs(obs), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, info = self.sim.step(self._action(action))
        if info["bad_action_entries"] and not self._warned_bad_action:
            self._warned_bad_action = True
            warnings.warn(
                f"ScorpionNavEnv: action {np.asarray(action).tolist()} has non-finite entries; "
                "they count as 0 (info['bad_action_entries'] counts them; warned once per env)",
                RuntimeWarning,
                stacklevel=2,
            )
        info["is_success"] = bool(not terminated and info["distance_cm"] <= MARGIN_CM)
        return self._obs(obs), float(reward), bool(terminated), False, info

    def set_target(self, target_cm: Any) -> None:
        self.sim.set_target(target_cm)

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            gym.logger.warn("render() called without render_mode='rgb_array'")
            return None
        if self._renderer is None:
            import mujoco

            from scorpion_mjx.evaluation.video import make_renderer, tracking_camera

            width, height = self._size
            self._renderer = make_renderer(self.sim.model, width, height)
            base = mujoco.mj_name2id(self.sim.model, mujoco.mjtObj.mjOBJ_BODY, BASE_BODY)
            self._camera = tracking_camera(base)
        from scorpion_mjx.evaluation.video import add_target_marker

        self._renderer.update_scene(self.sim.data, camera=self._camera)
        add_target_marker(self._renderer.scene, self.sim.target_cm)
        return self._renderer.render().copy()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def register() -> None:
    """Register ``ENV_ID`` with Gymnasium (idempotent)."""
    if ENV_ID not in gym.registry:
        gym.register(
            id=ENV_ID,
            entry_point="scorpion_mjx.gym_env:ScorpionNavEnv",
            max_episode_steps=task.TaskConfig().episode_steps,
        )
