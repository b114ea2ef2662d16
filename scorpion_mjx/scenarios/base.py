"""The scenario contract: one frozen dataclass per change of the world, with no-op hooks.

A scenario says, in physical units, one thing that differs from the nominal world (a floor
friction coefficient, a slope in degrees, a payload in kg, a weakened motor, a noisy sensor).
It acts through up to four hooks, each written once with the array module ``xp`` (``numpy``
or ``jax.numpy``) as the task math in :mod:`scorpion_mjx.task` is:

- ``edit_model(fields, robot)``: model fields (friction, masses, gains, gravity, margins). The
  same code edits a C ``mujoco.MjModel`` in place and builds a (vmapped, per-env) ``mjx.Model``
  for domain randomization (:mod:`scorpion_mjx.scenarios.fields`).
- ``episode_model(fields, robot, start)``: model fields that depend on where an episode
  starts (a slope "uphill towards the waypoint" depends on the start): applied at reset.
- ``terrain()``: a :class:`~scorpion_mjx.scenarios.terrain.Terrain` when the geometry of the
  world changes (a heightfield), which needs a model variant compiled once.
- the control and sensing path (``control``, ``sense_pose``, ``sense_obs``): what happens to a
  command between the policy and the actuator, and to the pose between the world and the
  observation (latency, dead band, noise, yaw drift). Both engines call these through
  :class:`~scorpion_mjx.scenarios.signals.SignalPath`, so the task math stays one copy.

Parameters may be JAX tracers (domain randomization draws them per env); range checks run only
on concrete numbers, and raise :class:`ScenarioError` naming the scenario, parameter and range.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any, ClassVar

from scorpion_mjx.scenarios.errors import ScenarioError  # noqa: F401 - re-exported

if TYPE_CHECKING:  # pragma: no cover
    from scorpion_mjx.scenarios.fields import Fields, RobotIndex


@dataclasses.dataclass(frozen=True)
class EpisodeStart:
    """Where an episode starts, for scenarios defined relative to the robot or its waypoint.

    ``yaw`` in rad (world frame), ``xy_cm`` and ``target_cm`` in cm (the task's units).
    """

    yaw: Any
    xy_cm: Any
    target_cm: Any


def is_concrete(value: Any) -> bool:
    """True for a plain Python / NumPy number (not a JAX tracer): range checks apply."""
    return isinstance(value, numbers.Number) or (
        hasattr(value, "shape") and getattr(value, "shape", None) == () and _numpy_scalar(value)
    )


def _numpy_scalar(value: Any) -> bool:
    import numpy as np

    return isinstance(value, np.generic | np.ndarray)


def check_range(
    scenario: str, param: str, value: Any, low: float, high: float, unit: str = ""
) -> None:
    """Raise ``ScenarioError`` unless ``low <= value <= high`` (skipped for tracers)."""
    if not is_concrete(value):
        return
    v = float(value)
    if not math.isfinite(v) or v < low or v > high:
        u = f" {unit}" if unit else ""
        raise ScenarioError(f"{scenario}: {param}={value!r} is outside [{low}, {high}]{u}")


def check_choice(scenario: str, param: str, value: Any, choices: Sequence[Any]) -> None:
    if value not in choices:
        raise ScenarioError(f"{scenario}: {param}={value!r}; expected one of {tuple(choices)}")


@dataclasses.dataclass(frozen=True)
class Scenario:
    """Base of every scenario: all hooks are no-ops; subclasses override the ones they need.

    Subclasses are frozen dataclasses whose fields are the physical parameters (units in their
    names or docstrings) and whose defaults are the severity stated in the scenario table.
    """

    #: Registry name (``scorpion_mjx.scenarios.registry``).
    name: ClassVar[str] = "nominal"
    #: One line: what it means physically.
    summary: ClassVar[str] = "the nominal world: flat floor, friction 1, the robot as built"

    # -------------------------------------------------------------- composition
    def parts(self) -> tuple[Scenario, ...]:
        """The single scenarios this one is made of (itself, or a composite's members)."""
        return (self,)

    def __add__(self, other: Scenario) -> Scenario:
        return compose(self, other)

    def __iter__(self) -> Iterator[Scenario]:
        return iter(self.parts())

    def label(self) -> str:
        """``name(param=value, ...)``: the kind and every parameter, for tables and logs."""
        params = ", ".join(f"{f.name}={getattr(self, f.name)!r}" for f in dataclasses.fields(self))
        return f"{self.name}({params})" if params else self.name

    # ------------------------------------------------------------------- hooks
    def edit_model(self, fields: Fields, robot: RobotIndex) -> None:
        """Edit model fields (called once per model; vmapped for domain randomization)."""

    def episode_model(self, fields: Fields, robot: RobotIndex, start: EpisodeStart) -> None:
        """Edit model fields that depend on the episode's start (called at every reset)."""

    @property
    def has_episode_model(self) -> bool:
        return type(self).episode_model is not Scenario.episode_model

    def terrain(self) -> Scenario | None:  # a scenarios.terrain.Terrain (a Scenario)
        """The terrain this scenario needs (a model variant), or None for the flat floor."""
        return None

    # Control and sensing path. ``carry`` is this scenario's own state (a dict of arrays),
    # made by ``init_carry`` at every reset.
    def init_carry(self, neutral_ctrl: Any, xp: Any) -> dict[str, Any]:
        """This scenario's state at a reset; ``neutral_ctrl``: the controls of a zero action."""
        return {}

    def control(
        self, carry: dict[str, Any], ctrl: Any, robot: RobotIndex, dt: float, xp: Any
    ) -> tuple[dict[str, Any], Any]:
        """Controls of ``task.POLICY_ACTUATORS`` (rad/s, rad/s, rad) -> what the actuators get."""
        return carry, ctrl

    def sense_pose(self, pos: Any, quat: Any, time: Any, xp: Any) -> tuple[Any, Any]:
        """The base pose (m, quaternion w-first) -> the pose the observer reports."""
        return pos, quat

    #: Standard normal draws ``sense_obs`` needs per observation (0: none).
    def noise_size(self, obs_size: int) -> int:
        return 0

    def sense_obs(self, obs: Any, normals: Any, xp: Any) -> Any:
        """The task's observation -> what the policy gets (``normals``: ``noise_size`` draws)."""
        return obs


# ---------------------------------------------------------------- composition
# Composition: several scenarios at once, in an order that does not depend on how they were
# listed.
#
# Every member's model edits touch fields no other kind of scenario touches, or add/multiply
# (which commute), so applying them in any order gives the same model; :func:`compose` still
# sorts the members into one canonical order (the control path needs one: latency first, then
# the drive's faults), and refuses two of the same kind (say which one wins instead: two
# frictions contradict each other) and two terrains.

#: Where a kind of scenario sits in the canonical order (lower first); others follow by name.
#: Only the control path's order matters: the command is delayed as sent, then the drive
#: (dead band, backlash) and the stuck tail act on what arrives.
CONTROL_ORDER: dict[str, int] = {"latency": 0, "deadband": 1, "backlash": 2, "tail_stuck": 3}


def _order(s: Scenario) -> tuple[int, str]:
    return (CONTROL_ORDER.get(s.name, 100), s.name)


@dataclasses.dataclass(frozen=True)
class Composite(Scenario):
    """Several scenarios applied together (make it with :func:`compose` or ``a + b``)."""

    name: ClassVar[str] = "composite"
    summary: ClassVar[str] = "several scenarios at once"

    members: tuple[Scenario, ...] = ()

    def parts(self) -> tuple[Scenario, ...]:
        return self.members

    def label(self) -> str:
        return " + ".join(p.label() for p in self.members) if self.members else "nominal"

    def edit_model(self, fields: Fields, robot: RobotIndex) -> None:
        for p in self.members:
            p.edit_model(fields, robot)

    def episode_model(self, fields: Fields, robot: RobotIndex, start: EpisodeStart) -> None:
        for p in self.members:
            if p.has_episode_model:
                p.episode_model(fields, robot, start)

    @property
    def has_episode_model(self) -> bool:
        return any(p.has_episode_model for p in self.members)

    def terrain(self) -> Any:
        terrains = [p.terrain() for p in self.members if p.terrain() is not None]
        return terrains[0] if terrains else None


def compose(*scenarios: Scenario | None) -> Scenario:
    """One scenario made of ``scenarios`` (nested composites flattened, Nones and nominal
    dropped). One member is returned as itself; none gives the nominal ``Scenario()``."""
    flat: list[Scenario] = []
    for s in scenarios:
        if s is None:
            continue
        if not isinstance(s, Scenario):
            raise ScenarioError(f"compose: {s!r} is not a Scenario")
        flat.extend(p for p in s.parts() if type(p) is not Scenario)
    names = [p.name for p in flat]
    dupes = sorted({n for n in names if names.count(n) > 1})
    if dupes:
        raise ScenarioError(
            f"compose: more than one {', '.join(dupes)} scenario; give one with the combined "
            "parameters (e.g. weak_motor side='both', lost_foot legs=(...))"
        )
    if sum(p.terrain() is not None for p in flat) > 1:
        raise ScenarioError("compose: more than one terrain (rough, steps); choose one")
    flat.sort(key=_order)
    if not flat:
        return Scenario()
    if len(flat) == 1:
        return flat[0]
    return Composite(members=tuple(flat))
