"""The ground: floor friction and slope (as a tilt of gravity)."""

from __future__ import annotations

import dataclasses
import math
from typing import Any, ClassVar

from scorpion_mjx.scenarios.base import (
    EpisodeStart,
    Scenario,
    check_choice,
    check_range,
)
from scorpion_mjx.scenarios.fields import Fields, RobotIndex

#: Standard gravity (m/s^2), the model's |opt.gravity|.
GRAVITY = 9.81
#: MuJoCo Warp's copy of the impratio option in an ``mjx.Model`` (impl="warp"): 1/sqrt(impratio).
WARP_IMPRATIO = "opt._impl.impratio_invsqrt"


@dataclasses.dataclass(frozen=True)
class Friction(Scenario):
    """Coulomb (sliding) friction coefficient ``mu`` of every floor contact, dimensionless.

    MuJoCo combines the friction of two touching geoms by their maximum (equal priorities), so
    lowering the floor's alone changes nothing while the feet keep 1.0: the sliding
    coefficient of the floor and of every robot collision geom is set to ``mu``. Torsional and
    rolling friction keep their values. Real floors: tile, polished wood, dust 0.3-0.6; rubber
    on concrete ~1. Range 0.05-3.

    With a pyramidal friction cone, MuJoCo regularizes each pyramid edge with
    R = 2 mu^2 (1 + mu^2) R0 / impratio, so below mu = 1 the contacts get stiffer as mu falls
    (20x at mu = 0.3, 48x at 0.2) and the solver's few iterations no longer converge (the
    cause of the bad-QACC blow-ups at low friction, ``docs/physics_validity.md``). For
    ``mu < 1`` this scenario therefore also scales ``opt.impratio`` by
    ``impratio_factor(mu) = mu^2 (1 + mu^2) / 2``, which keeps R at its mu = 1 value: the
    friction limit is mu, the contact as soft and well conditioned as at mu = 1. (An elliptic
    cone has no such factor and is left alone.)
    """

    name: ClassVar[str] = "friction"
    summary: ClassVar[str] = "sliding friction coefficient of the floor contacts"

    mu: float = 0.3

    def __post_init__(self) -> None:
        check_range(self.name, "mu", self.mu, 0.05, 3.0)

    def edit_model(self, fields: Fields, robot: RobotIndex) -> None:
        fields.at_set("geom_friction", (list(robot.contact_geoms), 0), self.mu)
        if robot.pyramidal:
            xp = fields.xp
            factor = impratio_factor(xp.asarray(self.mu, dtype=float), xp)
            impratio = fields.get("opt.impratio") * factor
            fields.set("opt.impratio", impratio)
            # MuJoCo Warp reads 1/sqrt(impratio), computed once by mjx.put_model.
            if fields.has(WARP_IMPRATIO):
                fields.set(WARP_IMPRATIO, 1.0 / xp.sqrt(impratio))


def impratio_factor(mu: Any, xp: Any) -> Any:
    """min(1, mu^2 (1 + mu^2) / 2): the impratio scale that keeps a pyramidal contact's edge
    regularization (R = 2 mu^2 (1 + mu^2) R0 / impratio) at its mu = 1 value for mu < 1."""
    return xp.minimum(1.0, 0.5 * mu * mu * (1.0 + mu * mu))


SLOPE_DIRECTIONS: tuple[str, ...] = ("up", "down", "across")
SLOPE_FRAMES: tuple[str, ...] = ("world", "heading", "target")


@dataclasses.dataclass(frozen=True)
class Slope(Scenario):
    """A plane inclined by ``degrees``, simulated by tilting gravity (the floor stays z = 0).

    ``direction`` says which way is uphill relative to a reference direction: "up" (uphill
    along it), "down" (downhill along it) or "across" (uphill 90 deg to its left). The
    reference (``frame``): "target" = from the episode's start towards its waypoint (so "up"
    means the robot has to climb to its goal); "heading" = the robot's heading at the start;
    "world" = the world azimuth ``azimuth_deg`` (0 = +x, counter-clockwise), the same for every
    episode, which is a plain model field (``opt.gravity``) and so can be randomized per env.
    "target" and "heading" depend on the start and are set at every reset.

    A tilted gravity is the exact physics of a uniform slope of unbounded extent; the
    observation still reports roll and pitch relative to the floor (as if the attitude were
    measured relative to the slope). Range 0-30 deg.
    """

    name: ClassVar[str] = "slope"
    summary: ClassVar[str] = "inclined ground (gravity tilted), uphill/downhill/across"

    degrees: float = 5.0
    direction: str = "up"
    frame: str = "target"
    azimuth_deg: float = 0.0

    def __post_init__(self) -> None:
        check_range(self.name, "degrees", self.degrees, 0.0, 30.0, "deg")
        check_choice(self.name, "direction", self.direction, SLOPE_DIRECTIONS)
        check_choice(self.name, "frame", self.frame, SLOPE_FRAMES)
        check_range(self.name, "azimuth_deg", self.azimuth_deg, -360.0, 360.0, "deg")

    def uphill_azimuth(self, reference: Any, xp: Any) -> Any:
        """Azimuth (rad, world frame) of the uphill direction for a reference azimuth."""
        offset = {"up": 0.0, "down": math.pi, "across": 0.5 * math.pi}[self.direction]
        return reference + offset

    def gravity(self, reference: Any, xp: Any) -> Any:
        """opt.gravity (m/s^2) for the slope: uphill along ``uphill_azimuth(reference)``."""
        theta = xp.deg2rad(xp.asarray(self.degrees, dtype=float))
        alpha = self.uphill_azimuth(reference, xp)
        s = GRAVITY * xp.sin(theta)
        return xp.stack([-s * xp.cos(alpha), -s * xp.sin(alpha), -GRAVITY * xp.cos(theta)])

    def edit_model(self, fields: Fields, robot: RobotIndex) -> None:
        if self.frame == "world":
            xp = fields.xp
            ref = xp.deg2rad(xp.asarray(self.azimuth_deg, dtype=float))
            fields.set("opt.gravity", self.gravity(ref, xp))

    def episode_model(self, fields: Fields, robot: RobotIndex, start: EpisodeStart) -> None:
        xp = fields.xp
        if self.frame == "world":
            return
        if self.frame == "heading":
            ref = xp.asarray(start.yaw, dtype=float)
        else:
            to_target = xp.asarray(start.target_cm, dtype=float) - xp.asarray(
                start.xy_cm, dtype=float
            )
            ref = xp.arctan2(to_target[1], to_target[0])
        fields.set("opt.gravity", self.gravity(ref, xp))

    @property
    def has_episode_model(self) -> bool:
        return self.frame != "world"
