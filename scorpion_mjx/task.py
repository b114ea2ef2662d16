"""The paper's waypoint task, written once for both ``numpy`` and ``jax.numpy``.

Everything that defines the task — observation, action scaling, reward, start distribution,
termination and the waypoint frame — lives here and nowhere else. The MJX environment, the C
MuJoCo backend, the NumPy replay and the Gymnasium wrapper all call these functions, passing the
array module (``xp``) they work with. Two copies of this math is the bug this module exists to
prevent.

Units: the model is in SI metres; the paper's task is in centimetres (arena x, y in [-100, 100]).
Positions enter these functions in metres and targets in centimetres, as the paper states them.

Source: Agrawal et al., "Control of a Nature-inspired Scorpion using Reinforcement Learning",
Section III (state, actions, rewards, training).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

#: Actuators driven by the policy, in action order (M_L, M_R, T).
POLICY_ACTUATORS: tuple[str, ...] = ("motor_left", "motor_right", "tail")
#: Servo actuators held at a fixed angle by the task (the claws are not part of the paper's action).
HELD_ACTUATORS: tuple[str, ...] = ("claw_left", "claw_right")

OBSERVATION_KINDS: tuple[str, ...] = (
    "paper",
    "sincos_yaw",
    "body_frame",
    "heading_frame",
    "heading_frame_cranks",
)
#: Observation kinds that also read the two cranks' speeds (``observation(crank_speed=...)``).
CRANK_OBSERVATIONS: frozenset[str] = frozenset({"heading_frame_cranks"})


@dataclasses.dataclass(frozen=True)
class TaskConfig:
    """The paper's task with its values as named defaults (Section III)."""

    #: Half side of the square arena in cm: x, y in [-100, 100].
    arena_half_cm: float = 100.0
    #: Positions are divided by this (cm) in the observation so the arena maps to [-1, 1].
    obs_position_scale_cm: float = 100.0
    #: Motor actions in [-1, 1] are scaled to crank speed by this (rad/s).
    motor_speed_scale: float = 3.5
    #: Tail angle = tail_scale * T + tail_offset (rad), i.e. [-0.47, 0.26] rad.
    tail_scale: float = 0.365
    tail_offset: float = -0.105
    #: Angle (rad) the claw servos are held at.
    claw_hold_angle: float = 0.0
    #: r_t = reward_per_cm * ||(x, y) - target|| with the distance in cm.
    reward_per_cm: float = -2e-3
    #: Not the paper's (0 = its reward): a reward added on every step the base is within
    #: ``reward_inside_cm`` of the target. The paper's reward is linear, so holding the waypoint
    #: is worth only 0.002 per cm per step more than stopping just outside the criterion's
    #: margin. A bonus of 0.02 makes the inside worth as much as 10 cm. From a fresh policy
    #: under the robust draws it did not help (2026-12-18); from the imitation of the heading
    #: controller it kept the hold that the paper's reward lost (2026-12-22, docs/training.md),
    #: and the robust presets set it.
    reward_inside_bonus: float = 0.0
    #: Radius (cm) of that bonus and of ``reward_inside_action``: the criterion's margin.
    reward_inside_cm: float = 5.0
    #: Not the paper's (0 = off): on every step the base is within ``reward_inside_cm`` of the
    #: target, minus this times ``|M_L| + |M_R|`` (the motor actions, tail excluded). Why: the
    #: robust policy held the waypoint with small corrective commands, which move the robot
    #: differently in C MuJoCo and PyBullet; the heading controller stands still inside 2.5 cm.
    #: Measured 2026-12-22 (docs/training.md, "Standing still at the waypoint"): 0.05 and 0.1
    #: kept the C MuJoCo rows, PyBullet nominal 23 and 19 / 25 (21 without): no preset sets it.
    #: Needs the action: ``reward(..., action=)``.
    reward_inside_action: float = 0.0
    #: One control step (s) and the episode length in control steps (50 s).
    control_dt: float = 0.1
    episode_steps: int = 500
    #: Which observation: "paper" = (x/100, y/100, roll, pitch, yaw) relative to the target;
    #: "sincos_yaw" = (x/100, y/100, roll, pitch, sin yaw, cos yaw); "body_frame" = target
    #: position in the heading frame /100, roll, pitch, sin yaw, cos yaw; "heading_frame" = the
    #: same without sin/cos yaw (target in the heading frame /100, roll, pitch): invariant to a
    #: rotation of the whole scene about z, as the task itself is, so the policy cannot tie its
    #: gait to the absolute heading; "heading_frame_cranks" = heading_frame and the two cranks'
    #: speeds (left, right) / ``motor_speed_scale``: not the paper's; it shows the drive's
    #: effect, so a policy can see a crank that does not turn as commanded (a weak motor, a
    #: dead band) where the pose alone does not change.
    observation: str = "paper"
    #: The body counts as flipped when the z component of its up axis falls below this.
    flipped_up_z: float = 0.0
    #: Distance (cm) charged for every remaining step when an episode ends on invalid physics.
    #: Larger than any distance reachable in an episode (start <= 141 cm from the target,
    #: walking speed well under 8 cm/s for 50 s), so that ending early never pays.
    worst_case_distance_cm: float = 600.0

    def __post_init__(self) -> None:
        if self.observation not in OBSERVATION_KINDS:
            raise ValueError(
                f"TaskConfig.observation={self.observation!r}; expected one of {OBSERVATION_KINDS}"
            )
        if self.episode_steps <= 0 or self.control_dt <= 0:
            raise ValueError("TaskConfig.episode_steps and control_dt must be positive")
        if not (self.reward_inside_bonus >= 0 and self.reward_inside_cm > 0):
            raise ValueError(
                "TaskConfig.reward_inside_bonus must be >= 0 and reward_inside_cm > 0; got "
                f"{self.reward_inside_bonus!r}, {self.reward_inside_cm!r}"
            )
        if not (math.isfinite(self.reward_inside_action) and self.reward_inside_action >= 0):
            raise ValueError(
                "TaskConfig.reward_inside_action must be finite and >= 0; got "
                f"{self.reward_inside_action!r}"
            )

    @property
    def observation_size(self) -> int:
        return {
            "paper": 5,
            "sincos_yaw": 6,
            "body_frame": 6,
            "heading_frame": 4,
            "heading_frame_cranks": 6,
        }[self.observation]

    @property
    def uses_crank_speeds(self) -> bool:
        """The observation reads the cranks' speeds (``observation(crank_speed=...)``)."""
        return self.observation in CRANK_OBSERVATIONS

    @property
    def action_size(self) -> int:
        return len(POLICY_ACTUATORS)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> TaskConfig:
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = set(values) - known
        if unknown:
            raise ValueError(f"unknown TaskConfig keys: {sorted(unknown)}")
        return cls(**values)


def quat_to_rpy(quat: Any, xp: Any) -> Any:
    """Roll, pitch, yaw (rad, ZYX convention) of unit quaternions (..., 4), w first."""
    w, x, y, z = quat[..., 0], quat[..., 1], quat[..., 2], quat[..., 3]
    roll = xp.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    sinp = xp.clip(2.0 * (w * y - z * x), -1.0, 1.0)
    pitch = xp.arcsin(sinp)
    yaw = xp.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return xp.stack([roll, pitch, yaw], axis=-1)


def yaw_to_quat(yaw: Any, xp: Any) -> Any:
    """Unit quaternion (w, x, y, z) of a rotation by ``yaw`` about +z: a level body."""
    half = 0.5 * yaw
    zero = xp.zeros_like(half)
    return xp.stack([xp.cos(half), zero, zero, xp.sin(half)], axis=-1)


def up_z(quat: Any) -> Any:
    """z component of the body's +z axis in the world frame (1 = upright, -1 = upside down)."""
    x, y = quat[..., 1], quat[..., 2]
    return 1.0 - 2.0 * (x * x + y * y)


def relative_position_cm(base_pos_m: Any, target_cm: Any) -> Any:
    """Base (x, y) relative to the waypoint, in cm: the paper's shifted frame."""
    return base_pos_m[..., :2] * 100.0 - target_cm


def distance_cm(base_pos_m: Any, target_cm: Any, xp: Any) -> Any:
    rel = relative_position_cm(base_pos_m, target_cm)
    return xp.sqrt(xp.sum(rel * rel, axis=-1))


def observation(
    base_pos_m: Any,
    base_quat: Any,
    target_cm: Any,
    cfg: TaskConfig,
    xp: Any,
    crank_speed: Any = None,
) -> Any:
    """The policy's observation of the base pose relative to the waypoint.

    ``crank_speed``: the (left, right) crank joint speeds in rad/s, shape (..., 2); needed
    where ``cfg.uses_crank_speeds`` and ignored otherwise.
    """
    rel = relative_position_cm(base_pos_m, target_cm) / cfg.obs_position_scale_cm
    rpy = quat_to_rpy(base_quat, xp)
    roll, pitch, yaw = rpy[..., 0], rpy[..., 1], rpy[..., 2]
    if cfg.observation == "paper":
        parts = [rel[..., 0], rel[..., 1], roll, pitch, yaw]
    elif cfg.observation == "sincos_yaw":
        parts = [rel[..., 0], rel[..., 1], roll, pitch, xp.sin(yaw), xp.cos(yaw)]
    else:  # body_frame / heading_frame: the target as seen from the heading frame
        c, s = xp.cos(yaw), xp.sin(yaw)
        tx, ty = -rel[..., 0], -rel[..., 1]  # target minus base, world axes
        parts = [c * tx + s * ty, -s * tx + c * ty, roll, pitch]
        if cfg.observation == "body_frame":
            parts += [xp.sin(yaw), xp.cos(yaw)]
    if cfg.uses_crank_speeds:
        if crank_speed is None:
            raise ValueError(
                f"TaskConfig.observation={cfg.observation!r} needs the cranks' speeds "
                "(observation(..., crank_speed=...))"
            )
        if crank_speed.shape[-1] != 2:
            raise ValueError(f"crank_speed: last axis {crank_speed.shape[-1]} != 2 (left, right)")
        speed = crank_speed / cfg.motor_speed_scale
        parts += [speed[..., 0].astype(roll.dtype), speed[..., 1].astype(roll.dtype)]
    return xp.stack(parts, axis=-1)


@dataclasses.dataclass(frozen=True)
class ObservationField:
    """One entry of the observation vector, described for people (exported models, docs)."""

    name: str
    unit: str
    meaning: str


def observation_fields(cfg: TaskConfig) -> tuple[ObservationField, ...]:
    """Name, unit and meaning of each entry of ``observation(...)`` for ``cfg``, in order.

    Written beside ``observation`` so that the two change together; tests/test_task.py checks
    every named entry against the value ``observation`` computes.
    """
    pos = f"{cfg.obs_position_scale_cm:g} cm"
    per = f"/ {cfg.obs_position_scale_cm:g} cm"
    rel = (
        ObservationField("base_rel_x", pos, f"base x minus waypoint x, world axes, {per}"),
        ObservationField("base_rel_y", pos, f"base y minus waypoint y, world axes, {per}"),
    )
    heading = (
        ObservationField(
            "target_forward",
            pos,
            f"waypoint minus base along the heading (world x turned by the base yaw), {per}",
        ),
        ObservationField(
            "target_left", pos, f"waypoint minus base, 90 deg left of the heading, {per}"
        ),
    )
    roll = ObservationField("roll", "rad", "base roll (ZYX Euler angles of the base)")
    pitch = ObservationField("pitch", "rad", "base pitch (ZYX Euler angles), in [-pi/2, pi/2]")
    yaw = ObservationField("yaw", "rad", "base yaw from world +x, counter-clockwise, in [-pi, pi]")
    sin_yaw = ObservationField("sin_yaw", "1", "sin(base yaw)")
    cos_yaw = ObservationField("cos_yaw", "1", "cos(base yaw)")
    scale = f"{cfg.motor_speed_scale:g} rad/s"
    cranks = tuple(
        ObservationField(
            f"crank_speed_{side}", scale, f"{side} crank joint speed / {scale} (full command)"
        )
        for side in ("left", "right")
    )
    return {
        "paper": (*rel, roll, pitch, yaw),
        "sincos_yaw": (*rel, roll, pitch, sin_yaw, cos_yaw),
        "body_frame": (*heading, roll, pitch, sin_yaw, cos_yaw),
        "heading_frame": (*heading, roll, pitch),
        "heading_frame_cranks": (*heading, roll, pitch, *cranks),
    }[cfg.observation]


#: Sign of each observation entry under the left-right mirror (see ``mirror_observation``),
#: taken after ``_MIRROR_ORDER``'s reordering.
_MIRROR_SIGNS: dict[str, tuple[float, ...]] = {
    # rel x, rel y, roll, pitch, yaw: y, roll and yaw change sign
    "paper": (1.0, -1.0, -1.0, 1.0, -1.0),
    "sincos_yaw": (1.0, -1.0, -1.0, 1.0, -1.0, 1.0),
    # target forward, target left, roll, pitch (, sin yaw, cos yaw)
    "body_frame": (1.0, -1.0, -1.0, 1.0, -1.0, 1.0),
    "heading_frame": (1.0, -1.0, -1.0, 1.0),
    # ... and the crank speeds, which trade places (as the motors do)
    "heading_frame_cranks": (1.0, -1.0, -1.0, 1.0, 1.0, 1.0),
}
#: Entries that trade places under the mirror (the rest keep theirs).
_MIRROR_ORDER: dict[str, tuple[int, ...]] = {"heading_frame_cranks": (0, 1, 2, 3, 5, 4)}
#: Action order under the mirror: the two motors trade places, the tail (on the midline) stays.
MIRROR_ACTION_ORDER: tuple[int, ...] = (1, 0, 2)


def mirror_observation(obs: Any, cfg: TaskConfig, xp: Any) -> Any:
    """The observation of the mirror image of the scene in the world's x-z plane.

    The robot is symmetric about its sagittal plane (left and right legs, motors, claws) and
    the task is symmetric about the world x axis (the start distribution and the reward), so
    mirroring a state keeps it a state of the task: ``y``, roll and yaw change sign, the two
    cranks' speeds trade places, and the
    mirrored robot under ``mirror_action(a)`` moves as the mirror image of the robot under
    ``a`` (tests/test_mirror.py checks this on C MuJoCo). A policy with
    ``pi(mirror_observation(s)) == mirror_action(pi(s))`` uses both motors alike.
    """
    signs = xp.asarray(_MIRROR_SIGNS[cfg.observation], dtype=obs.dtype)
    if obs.shape[-1] != signs.shape[0]:
        raise ValueError(
            f"mirror_observation: last axis {obs.shape[-1]} != {signs.shape[0]} entries of the "
            f"{cfg.observation!r} observation"
        )
    order = _MIRROR_ORDER.get(cfg.observation)
    if order is not None:
        obs = obs[..., xp.asarray(order)]
    return obs * signs


def mirror_action(action: Any, xp: Any) -> Any:
    """(M_L, M_R, T) -> (M_R, M_L, T): the action of the mirror image (``mirror_observation``)."""
    if action.shape[-1] != len(MIRROR_ACTION_ORDER):
        raise ValueError(
            f"mirror_action: last axis {action.shape[-1]} != {len(MIRROR_ACTION_ORDER)} actions"
        )
    return action[..., xp.asarray(MIRROR_ACTION_ORDER)]


def sanitize_action(action: Any, xp: Any) -> tuple[Any, Any]:
    """Replace non-finite entries by 0 and clip to [-1, 1]; also return how many were bad."""
    finite = xp.isfinite(action)
    clean = xp.clip(xp.where(finite, action, 0.0), -1.0, 1.0)
    bad = xp.sum(xp.logical_not(finite), axis=-1)
    return clean, bad


def action_to_controls(action: Any, cfg: TaskConfig, xp: Any) -> Any:
    """Policy action (M_L, M_R, T) in [-1, 1] -> actuator controls for POLICY_ACTUATORS.

    Motors: crank speed in rad/s (velocity servos); tail: servo angle in rad.
    Non-finite actions count as 0 and everything is clipped (see ``sanitize_action``).
    """
    clean, _ = sanitize_action(action, xp)
    motors = clean[..., :2] * cfg.motor_speed_scale
    tail = clean[..., 2:3] * cfg.tail_scale + cfg.tail_offset
    return xp.concatenate([motors, tail], axis=-1)


@dataclasses.dataclass(frozen=True)
class ActionField:
    """One entry of the policy action in [-1, 1]: the actuator control is ``scale * a + offset``."""

    name: str
    actuator: str
    quantity: str
    unit: str
    scale: float
    offset: float

    @property
    def control_range(self) -> tuple[float, float]:
        """The control values that actions in [-1, 1] map to."""
        ends = (self.offset - self.scale, self.offset + self.scale)
        return min(ends), max(ends)


def action_fields(cfg: TaskConfig) -> tuple[ActionField, ...]:
    """The action entries in order (``POLICY_ACTUATORS``) with ``action_to_controls``'s scaling.

    Written beside ``action_to_controls``; tests/test_task.py checks that the two agree.
    """
    motor = cfg.motor_speed_scale
    return (
        ActionField("M_L", POLICY_ACTUATORS[0], "left crank speed", "rad/s", motor, 0.0),
        ActionField("M_R", POLICY_ACTUATORS[1], "right crank speed", "rad/s", motor, 0.0),
        ActionField(
            "T", POLICY_ACTUATORS[2], "tail servo angle", "rad", cfg.tail_scale, cfg.tail_offset
        ),
    )


def reward(base_pos_m: Any, target_cm: Any, cfg: TaskConfig, xp: Any, action: Any = None) -> Any:
    """r_t = -2e-3 * ||(x, y)|| in cm, in the frame shifted to the waypoint (eq. 4), plus
    ``reward_inside_bonus`` and minus ``reward_inside_action * (|M_L| + |M_R|)`` within
    ``reward_inside_cm`` of it (both 0 by default: the paper's reward).

    ``action``: the step's (sanitized) action ``(..., 3)``; needed only where
    ``cfg.reward_inside_action`` is set (ValueError without it)."""
    dist = distance_cm(base_pos_m, target_cm, xp)
    r = cfg.reward_per_cm * dist
    if cfg.reward_inside_bonus:
        r = r + xp.where(dist < cfg.reward_inside_cm, cfg.reward_inside_bonus, 0.0)
    if cfg.reward_inside_action:
        if action is None:
            raise ValueError("TaskConfig.reward_inside_action is set: reward() needs the action")
        if action.shape[-1] != cfg.action_size:
            raise ValueError(f"action: last axis {action.shape[-1]} != {cfg.action_size}")
        effort = xp.abs(action[..., 0]) + xp.abs(action[..., 1])
        r = r - xp.where(dist < cfg.reward_inside_cm, cfg.reward_inside_action * effort, 0.0)
    return r


def invalid_physics(qpos: Any, qvel: Any, base_quat: Any, cfg: TaskConfig, xp: Any) -> Any:
    """True where the state is unusable: any NaN/inf, or the body flipped over."""
    bad = xp.logical_not(xp.all(xp.isfinite(qpos), axis=-1) & xp.all(xp.isfinite(qvel), axis=-1))
    return bad | (up_z(base_quat) < cfg.flipped_up_z)


def termination_penalty(steps_before: Any, cfg: TaskConfig, xp: Any) -> Any:
    """Reward (<= 0) of the step on which the physics became invalid: that step and every
    step the episode had left, all charged at the worst-case distance.

    ``steps_before`` is the number of control steps taken before this one. The reward is
    always negative, so ending early would raise the return; charging the rest of the episode
    at the worst distance makes ending never attractive. Past the episode length (e.g. the
    1000-step evaluations) the step itself is still charged.
    """
    remaining = xp.maximum(cfg.episode_steps - steps_before, 1)
    return remaining * cfg.reward_per_cm * cfg.worst_case_distance_cm


def start_pose(uniforms: Any, cfg: TaskConfig, xp: Any) -> tuple[Any, Any]:
    """Map uniforms in [0, 1)^3 to a start: (x, y) in cm uniform over the arena, yaw in [-pi, pi).

    Each backend draws the uniforms its own way (a JAX key or a NumPy Generator) and this one
    function turns them into the paper's start distribution. Returns (xy_cm, yaw).
    """
    xy_cm = (2.0 * uniforms[..., :2] - 1.0) * cfg.arena_half_cm
    yaw = (2.0 * uniforms[..., 2] - 1.0) * math.pi
    return xy_cm, yaw
