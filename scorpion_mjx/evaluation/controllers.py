"""A hand-written heading controller: the baseline that runs through the policy's code path.

Like :class:`scorpion_mjx.policy.Policy`, a controller is a callable ``obs -> action`` with
``action`` in [-1, 1]^3 = (M_L, M_R, T) and a ``metadata`` dict. It reads the task's observation
(by default the paper's ``(x/100, y/100, roll, pitch, yaw)`` of the base relative to the
waypoint), so it sees exactly what the policy sees:

* far from facing the waypoint: turn on the spot (opposite motor commands);
* roughly facing it: walk forward on both motors with proportional steering;
* slow down inside ``slow_radius_cm`` and stop inside ``stop_radius_cm``.

Works on a single observation ``(obs_size,)`` or a batch ``(n, obs_size)``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from scorpion_mjx import task


def wrap_angle(a: np.ndarray) -> np.ndarray:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class HeadingController:
    """Turn toward the waypoint, walk when facing it, stop at it."""

    def __init__(
        self,
        task_config: task.TaskConfig | None = None,
        *,
        turn_threshold_rad: float = 0.6,
        turn_speed: float = 0.8,
        walk_speed: float = 1.0,
        steer_gain: float = 1.2,
        slow_radius_cm: float = 20.0,
        stop_radius_cm: float = 2.5,
        min_walk: float = 0.25,
        tail: float = 0.0,
    ) -> None:
        self.cfg = task_config if task_config is not None else task.TaskConfig()
        self.turn_threshold_rad = turn_threshold_rad
        self.turn_speed = turn_speed
        self.walk_speed = walk_speed
        self.steer_gain = steer_gain
        self.slow_radius_cm = slow_radius_cm
        self.stop_radius_cm = stop_radius_cm
        self.min_walk = min_walk
        self.tail = tail
        self.metadata: dict[str, Any] = {
            "kind": "heading_controller",
            "task": self.cfg.to_dict(),
            "params": {
                "turn_threshold_rad": turn_threshold_rad,
                "turn_speed": turn_speed,
                "walk_speed": walk_speed,
                "steer_gain": steer_gain,
                "slow_radius_cm": slow_radius_cm,
                "stop_radius_cm": stop_radius_cm,
                "min_walk": min_walk,
                "tail": tail,
            },
        }

    def target_in_heading_frame(self, obs: Any, xp: Any = np) -> tuple[Any, Any]:
        """(forward, left) offset of the waypoint from the base in cm, in the heading frame, read
        from the observation as the controller reads it (training/controller_loss.py masks by
        it too)."""
        s = self.cfg.obs_position_scale_cm
        if self.cfg.observation in ("body_frame", "heading_frame", "heading_frame_cranks"):
            return obs[..., 0] * s, obs[..., 1] * s
        if self.cfg.observation == "paper":
            yaw = obs[..., 4]
        else:  # sincos_yaw
            yaw = xp.arctan2(obs[..., 4], obs[..., 5])
        tx, ty = -obs[..., 0] * s, -obs[..., 1] * s  # target minus base, world axes
        c, sn = xp.cos(yaw), xp.sin(yaw)
        return c * tx + sn * ty, -sn * tx + c * ty

    def actions(self, obs: Any, xp: Any = np) -> Any:
        """The controller's actions for ``obs`` in the array module ``xp`` (NumPy, or
        ``jax.numpy`` inside a jitted loss: training/controller_loss.py), one code for both."""
        fwd, left = self.target_in_heading_frame(obs, xp)
        dist = xp.hypot(fwd, left)
        err = xp.arctan2(left, fwd)  # heading error, + = waypoint to the left
        # Turning left (counter-clockwise) needs the right side forward and the left side back.
        turn = xp.clip(err / self.turn_threshold_rad, -1.0, 1.0) * self.turn_speed
        turning = xp.abs(err) > self.turn_threshold_rad
        speed = self.walk_speed * xp.clip(dist / self.slow_radius_cm, self.min_walk, 1.0)
        steer = xp.clip(self.steer_gain * err, -1.0, 1.0) * speed
        m_left = xp.where(turning, -turn, speed - steer)
        m_right = xp.where(turning, turn, speed + steer)
        stop = dist < self.stop_radius_cm
        m_left = xp.where(stop, 0.0, m_left)
        m_right = xp.where(stop, 0.0, m_right)
        tail = xp.full_like(m_left, self.tail)
        return xp.clip(xp.stack([m_left, m_right, tail], axis=-1), -1.0, 1.0)

    def __call__(self, obs: Any) -> np.ndarray:
        return self.actions(np.asarray(obs, dtype=np.float64), np)
