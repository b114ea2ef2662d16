"""Sensing and control: observation noise, action latency, yaw drift, and the path both
engines run every scenario's control and sensing hooks through.

:class:`SignalPath` is the one place the control and observation of a scenario are applied:

- controls: ``task.action_to_controls`` (the task's scaling, unchanged) gives the commands of
  ``task.POLICY_ACTUATORS`` (M_L, M_R in rad/s, tail in rad); each scenario's ``control`` then
  transforms them, in the order of :func:`~scorpion_mjx.scenarios.base.compose` (latency
  first: it delays the command as sent; then the drive's faults);
- observation: each scenario's ``sense_pose`` transforms the base pose the observer reports,
  ``task.observation`` (unchanged) makes the observation from it, and ``sense_obs`` adds noise.

The C MuJoCo replay keeps the path's carry (latency buffer, backlash state) in Python and draws
noise with NumPy; the MJX env keeps it in ``State.info`` and draws with its JAX key. The same
functions run either way (``xp`` is ``numpy`` or ``jax.numpy``).
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

from scorpion_mjx.scenarios.base import Scenario, ScenarioError, check_range, is_concrete
from scorpion_mjx.scenarios.fields import RobotIndex


@dataclasses.dataclass(frozen=True)
class ObservationNoise(Scenario):
    """Gaussian noise of standard deviation ``sigma`` on every observation entry, in the
    observation's units: positions are cm / 100 (sigma 0.02 = 2 cm), angles rad (0.02 rad =
    1.1 deg). Fresh noise every control step. Range 0-0.5.
    """

    name: ClassVar[str] = "noise"
    summary: ClassVar[str] = "Gaussian noise on the observation"

    sigma: float = 0.02

    def __post_init__(self) -> None:
        check_range(self.name, "sigma", self.sigma, 0.0, 0.5)

    def noise_size(self, obs_size: int) -> int:
        return obs_size

    def sense_obs(self, obs: Any, normals: Any, xp: Any) -> Any:
        return obs + self.sigma * normals


MAX_LATENCY_STEPS = 10


@dataclasses.dataclass(frozen=True)
class ActionLatency(Scenario):
    """Commands reach the actuators ``steps`` control steps (0.1 s each) late: the action
    computed from observation k is applied during step k + steps. Until then the actuators get
    the commands of a zero action (motors still, tail at neutral). Range 0-10 steps.
    """

    name: ClassVar[str] = "latency"
    summary: ClassVar[str] = "commands applied whole control steps late"

    steps: int = 1

    def __post_init__(self) -> None:
        if is_concrete(self.steps) and float(self.steps) != int(self.steps):
            raise ScenarioError(f"latency: steps={self.steps!r} must be a whole number")
        check_range(self.name, "steps", self.steps, 0, MAX_LATENCY_STEPS, "control steps")
        if not is_concrete(self.steps):
            raise ScenarioError("latency: steps sizes a buffer and cannot be randomized")

    def init_carry(self, neutral_ctrl: Any, xp: Any) -> dict[str, Any]:
        neutral = xp.asarray(neutral_ctrl, dtype=float)
        return {"queue": xp.zeros((int(self.steps),) + neutral.shape) + neutral}

    def control(
        self, carry: dict[str, Any], ctrl: Any, robot: RobotIndex, dt: float, xp: Any
    ) -> tuple[dict[str, Any], Any]:
        if int(self.steps) == 0:
            return carry, ctrl
        queue = carry["queue"]
        return {"queue": xp.concatenate([queue[1:], ctrl[None]], axis=0)}, queue[0]


@dataclasses.dataclass(frozen=True)
class YawDrift(Scenario):
    """The observer's yaw drifts at ``deg_per_s`` (deg/s) from the true heading, starting at 0
    at every reset: an integrated gyro's bias (MEMS gyros: 0.01-0.5 deg/s uncompensated). The
    reported base orientation is the true one turned about the world z axis by the drift.
    Range -5 to 5 deg/s.
    """

    name: ClassVar[str] = "yaw_drift"
    summary: ClassVar[str] = "heading estimate drifting at a constant rate"

    deg_per_s: float = 0.2

    def __post_init__(self) -> None:
        check_range(self.name, "deg_per_s", self.deg_per_s, -5.0, 5.0, "deg/s")

    def sense_pose(self, pos: Any, quat: Any, time: Any, xp: Any) -> tuple[Any, Any]:
        half = 0.5 * xp.deg2rad(xp.asarray(self.deg_per_s, dtype=float)) * time
        c, s = xp.cos(half), xp.sin(half)
        w, x, y, z = quat[..., 0], quat[..., 1], quat[..., 2], quat[..., 3]
        # (c, 0, 0, s) * quat: a turn about the world z axis.
        turned = xp.stack([c * w - s * z, c * x - s * y, c * y + s * x, c * z + s * w], axis=-1)
        return pos, turned


class SignalPath:
    """The control and sensing hooks of a scenario, for one env (vmap it for a batch).

    ``carry`` is a dict (a pytree) with one entry per scenario that keeps state; make it with
    :meth:`init` at every reset.
    """

    def __init__(self, scenario: Scenario, robot: RobotIndex, obs_size: int, ctrl_size: int = 3):
        self.parts = tuple(scenario.parts())
        self.robot = robot
        self.obs_size = int(obs_size)
        self.ctrl_size = int(ctrl_size)
        base = Scenario
        self._controls = [p for p in self.parts if type(p).control is not base.control]
        self._poses = [p for p in self.parts if type(p).sense_pose is not base.sense_pose]
        self._noisy = [p for p in self.parts if p.noise_size(self.obs_size) > 0]
        self.noise_size = sum(p.noise_size(self.obs_size) for p in self.parts)

    @property
    def identity(self) -> bool:
        """True when no scenario touches the control or the observation."""
        return not (self._controls or self._poses or self._noisy)

    def init(self, neutral_ctrl: Any, xp: Any) -> dict[str, Any]:
        """The carry at a reset; ``neutral_ctrl`` = the controls of a zero action."""
        return {p.name: dict(p.init_carry(neutral_ctrl, xp)) for p in self._controls}

    def controls(self, carry: dict[str, Any], ctrl: Any, dt: float, xp: Any):
        """Policy-actuator commands -> what the actuators get; returns (carry, ctrl)."""
        carry = dict(carry)
        for p in self._controls:
            carry[p.name], ctrl = p.control(carry[p.name], ctrl, self.robot, dt, xp)
        return carry, ctrl

    def pose(self, pos: Any, quat: Any, time: Any, xp: Any) -> tuple[Any, Any]:
        for p in self._poses:
            pos, quat = p.sense_pose(pos, quat, time, xp)
        return pos, quat

    def observation(self, obs: Any, normals: Any, xp: Any) -> Any:
        """Observation -> what the policy gets; ``normals`` has ``noise_size`` entries."""
        start = 0
        for p in self._noisy:
            n = p.noise_size(self.obs_size)
            obs = p.sense_obs(obs, normals[..., start : start + n], xp)
            start += n
        return obs
