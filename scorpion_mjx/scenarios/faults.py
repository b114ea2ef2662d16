"""Faults of the drive and the legs: a weak motor, a dead band, backlash, a lost foot, a stuck
tail servo.

The weak motor and the lost foot are model fields (so they randomize per env); the dead band,
backlash and stuck tail act on the control path (what an actuator is commanded), which both
engines run through :class:`~scorpion_mjx.scenarios.signals.SignalPath`.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

from scorpion_mjx.scenarios.base import Scenario, ScenarioError, check_choice, check_range
from scorpion_mjx.scenarios.fields import Fields, RobotIndex

SIDES: tuple[str, ...] = ("left", "right", "both")
#: Indices of the motors in the control vector of ``task.POLICY_ACTUATORS`` (M_L, M_R, T).
_CTRL_INDEX = {"left": [0], "right": [1], "both": [0, 1]}
TAIL_CTRL_INDEX = 2
#: A foot's contact margin (m) under ``LostFoot``: a contact counts only deeper than this.
LOST_FOOT_MARGIN = -1.0


def _sides(side: str) -> list[str]:
    return ["left", "right"] if side == "both" else [side]


@dataclasses.dataclass(frozen=True)
class WeakMotor(Scenario):
    """The ``side`` drive motor (``"left"``, ``"right"`` or ``"both"``) at ``factor`` of its
    speed and torque: a worn gearmotor or a sagging supply.

    The motor is a velocity servo, force = kv (ctrl - speed), limited to +-1 N m. Its gain on
    the command is multiplied by ``factor`` (so the free-running speed for a command is
    ``factor`` times the commanded speed) and so is its force limit (torque); the damping term
    kv stays. Range 0-1.5 (0 = a dead motor that only brakes).
    """

    name: ClassVar[str] = "weak_motor"
    summary: ClassVar[str] = "one drive motor at a fraction of its speed and torque"

    side: str = "left"
    factor: float = 0.5

    def __post_init__(self) -> None:
        check_choice(self.name, "side", self.side, SIDES)
        check_range(self.name, "factor", self.factor, 0.0, 1.5)

    def edit_model(self, fields: Fields, robot: RobotIndex) -> None:
        ids = [robot.motor_actuators[s] for s in _sides(self.side)]
        fields.at_mul("actuator_gainprm", (ids, 0), self.factor)
        fields.at_mul("actuator_forcerange", (ids, slice(None)), self.factor)


@dataclasses.dataclass(frozen=True)
class LostFoot(Scenario):
    """Feet that no longer touch the ground (a broken foot or a leg bent up): ``legs`` names
    them, e.g. ``("left_leg1",)`` (legs 0-3 per side, 0 at the front).

    The leg still moves; its foot's contact margin is set to -1 m, so a contact with the floor
    would count only at a penetration deeper than 1 m, i.e. never. The margin is a model field
    in C MuJoCo and MJX alike, so it randomizes per env (``geom_contype`` is static in MJX).
    """

    name: ClassVar[str] = "lost_foot"
    summary: ClassVar[str] = "feet that no longer touch the ground"

    legs: tuple[str, ...] = ("left_leg1",)

    def __post_init__(self) -> None:
        if isinstance(self.legs, str):
            object.__setattr__(self, "legs", (self.legs,))
        if not self.legs:
            raise ScenarioError("lost_foot: legs is empty; name at least one, e.g. 'left_leg1'")
        if len(set(self.legs)) != len(self.legs):
            raise ScenarioError(f"lost_foot: legs {self.legs!r} names a leg twice")

    def edit_model(self, fields: Fields, robot: RobotIndex) -> None:
        geoms = [robot.foot(leg) for leg in self.legs]
        fields.at_set("geom_margin", geoms, LOST_FOOT_MARGIN)


@dataclasses.dataclass(frozen=True)
class MotorDeadband(Scenario):
    """The ``side`` motor's driver ignores commands below ``rad_s`` in magnitude (a dead band,
    in rad/s of crank speed): |command| < rad_s gives 0, larger commands pass unchanged.
    The task's full command is 3.5 rad/s. Range 0-5 rad/s.
    """

    name: ClassVar[str] = "deadband"
    summary: ClassVar[str] = "small motor commands are ignored"

    side: str = "left"
    rad_s: float = 1.0

    def __post_init__(self) -> None:
        check_choice(self.name, "side", self.side, SIDES)
        check_range(self.name, "rad_s", self.rad_s, 0.0, 5.0, "rad/s")

    def control(
        self, carry: dict[str, Any], ctrl: Any, robot: RobotIndex, dt: float, xp: Any
    ) -> tuple[dict[str, Any], Any]:
        idx = _CTRL_INDEX[self.side]
        motors = ctrl[..., idx]
        motors = xp.where(xp.abs(motors) < self.rad_s, 0.0 * motors, motors)
        return carry, _set_columns(ctrl, idx, motors, xp)


@dataclasses.dataclass(frozen=True)
class Backlash(Scenario):
    """Free play of ``play_deg`` degrees in the ``side`` motor's gearbox.

    After the commanded direction reverses, the output does not move until the motor has
    turned through the play. At the control step's resolution: each step the play still to
    take up is consumed at the commanded speed, and the crank is commanded the step's mean
    speed, command x (1 - play left / (|command| x control step)), clipped at 0. Range
    0-30 deg (gearmotors: 1-5 deg).
    """

    name: ClassVar[str] = "backlash"
    summary: ClassVar[str] = "gearbox free play on direction reversals"

    side: str = "left"
    play_deg: float = 5.0

    def __post_init__(self) -> None:
        check_choice(self.name, "side", self.side, SIDES)
        check_range(self.name, "play_deg", self.play_deg, 0.0, 30.0, "deg")

    def init_carry(self, neutral_ctrl: Any, xp: Any) -> dict[str, Any]:
        n = len(_CTRL_INDEX[self.side])
        # Start engaged (play taken up) in the forward direction.
        return {"sign": xp.ones(n), "left": xp.zeros(n)}

    def control(
        self, carry: dict[str, Any], ctrl: Any, robot: RobotIndex, dt: float, xp: Any
    ) -> tuple[dict[str, Any], Any]:
        idx = _CTRL_INDEX[self.side]
        cmd = ctrl[..., idx]
        sign = xp.sign(cmd)
        reversed_ = (sign != 0) & (sign != carry["sign"])
        play = xp.deg2rad(xp.asarray(self.play_deg, dtype=float))
        left = xp.where(reversed_, play, carry["left"])
        travel = xp.abs(cmd) * dt
        frac = xp.clip(1.0 - left / xp.maximum(travel, 1e-12), 0.0, 1.0)
        left = xp.maximum(left - travel, 0.0)
        new_sign = xp.where(sign != 0, sign, carry["sign"])
        return {"sign": new_sign, "left": left}, _set_columns(ctrl, idx, cmd * frac, xp)


@dataclasses.dataclass(frozen=True)
class TailStuck(Scenario):
    """The tail servo stuck at ``angle_rad`` (rad, the servo's angle; the task's commands span
    [-0.47, 0.26], neutral -0.105): it holds that angle whatever it is commanded.
    Range: the servo's control range, -0.6 to 0.4 rad.
    """

    name: ClassVar[str] = "tail_stuck"
    summary: ClassVar[str] = "tail servo holds one angle whatever it is commanded"

    angle_rad: float = -0.105

    def __post_init__(self) -> None:
        check_range(self.name, "angle_rad", self.angle_rad, -0.6, 0.4, "rad")

    def control(
        self, carry: dict[str, Any], ctrl: Any, robot: RobotIndex, dt: float, xp: Any
    ) -> tuple[dict[str, Any], Any]:
        stuck = xp.zeros_like(ctrl[..., TAIL_CTRL_INDEX : TAIL_CTRL_INDEX + 1]) + self.angle_rad
        return carry, _set_columns(ctrl, [TAIL_CTRL_INDEX], stuck, xp)


def _set_columns(ctrl: Any, idx: list[int], values: Any, xp: Any) -> Any:
    """``ctrl`` with its last-axis entries ``idx`` replaced (NumPy copy / JAX functional)."""
    if hasattr(ctrl, "at"):
        return ctrl.at[..., idx].set(values)
    out = xp.array(ctrl, copy=True)
    out[..., idx] = values
    return out
