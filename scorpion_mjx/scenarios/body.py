"""The robot's body as built: a payload on the shell, and leg geometry off by a tolerance."""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

import numpy as np

from scorpion_mjx.scenarios.base import Scenario, ScenarioError, check_range, is_concrete
from scorpion_mjx.scenarios.fields import Fields, RobotIndex


def quat_to_mat(q: Any, xp: Any) -> Any:
    """Rotation matrix of a unit quaternion (w, x, y, z)."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    return xp.stack(
        [
            xp.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)]),
            xp.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)]),
            xp.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]),
        ]
    )


def _point_inertia(mass: Any, r: Any, xp: Any) -> Any:
    """Inertia tensor of a point mass at offset ``r`` about the origin."""
    return mass * (xp.dot(r, r) * xp.eye(3) - xp.outer(r, r))


@dataclasses.dataclass(frozen=True)
class Payload(Scenario):
    """A point mass of ``mass_kg`` fixed to the base at ``pos_m`` (m, base frame: +x forward
    towards the claws, +z up; the default sits on the shell's top, 3 cm above the base origin).

    The base's mass (and the subtree masses above it), centre of mass and inertia change as for
    a rigid point mass attached:
    mass adds, the centre of mass moves to the mass-weighted mean, and the inertia about the
    new centre of mass adds both parts' parallel-axis terms. The inertia is kept in the base's
    principal frame (``body_iquat`` unchanged) and its products of inertia in that frame are
    dropped: exact for a payload on a principal axis through the centre of mass, and for the
    default (on the body's x-z plane) the dropped x-z product is below 2 % of the diagonal at
    0.4 kg. Range 0-2 kg (the robot weighs 0.8 kg), within 0.3 m of the base origin.
    """

    name: ClassVar[str] = "payload"
    summary: ClassVar[str] = "extra mass carried on the body"

    mass_kg: float = 0.4
    pos_m: tuple[float, float, float] = (0.0, 0.0, 0.03)

    def __post_init__(self) -> None:
        check_range(self.name, "mass_kg", self.mass_kg, 0.0, 2.0, "kg")
        if len(self.pos_m) != 3:
            raise ScenarioError(f"payload: pos_m must have 3 entries (m), got {self.pos_m!r}")
        for axis, v in zip("xyz", self.pos_m, strict=True):
            check_range(self.name, f"pos_m[{axis}]", v, -0.3, 0.3, "m")

    def edit_model(self, fields: Fields, robot: RobotIndex) -> None:
        xp = fields.xp
        b = robot.base_body
        m0 = fields.get("body_mass")[b]
        c0 = fields.get("body_ipos")[b]
        quat = fields.get("body_iquat")[b]
        diag = fields.get("body_inertia")[b]
        mp = xp.asarray(self.mass_kg, dtype=m0.dtype)
        p = xp.asarray(self.pos_m, dtype=c0.dtype)
        total = m0 + mp
        com = (m0 * c0 + mp * p) / total
        rot = quat_to_mat(quat, xp)
        inertia = rot @ xp.diag(diag) @ rot.T  # about c0, base frame
        inertia = inertia + _point_inertia(m0, c0 - com, xp) + _point_inertia(mp, p - com, xp)
        principal = xp.diagonal(rot.T @ inertia @ rot)
        fields.at_set("body_mass", b, total)
        # Subtree masses are compile-time sums: keep them consistent (subtree centres of mass).
        fields.at_add("body_subtreemass", list(robot.base_chain), mp)
        fields.at_set("body_ipos", b, com)
        fields.at_set("body_inertia", b, principal)


#: Tolerance patterns: unit offsets (x, z) per loop-closure site, one table row per seed.
N_TOLERANCE_PATTERNS = 64
_PATTERN_SEED = 20261217


def tolerance_patterns(nsites: int) -> np.ndarray:
    """(N_TOLERANCE_PATTERNS, nsites, 3) offsets in [-1, 1] on x and z (0 on y), fixed."""
    rng = np.random.default_rng(_PATTERN_SEED)
    xz = rng.uniform(-1.0, 1.0, size=(N_TOLERANCE_PATTERNS, nsites, 2))
    out = np.zeros((N_TOLERANCE_PATTERNS, nsites, 3))
    out[..., 0], out[..., 2] = xz[..., 0], xz[..., 1]
    return out


@dataclasses.dataclass(frozen=True)
class LegTolerance(Scenario):
    """Leg links off their drawn length: every loop-closure point of the four-bar legs
    (one ``connect`` site per loop, on its first link) moved by up to ``mm`` millimetres along
    x and z (the plane the legs move in), each offset uniform in [-mm, mm].

    ``seed`` picks one of 64 fixed offset patterns (so a seed can be drawn per env in domain
    randomization). The loops then close only by straining the connect constraints, as a
    printed part off by a tolerance does by straining its pins: the loop gap measured under
    this scenario includes the built-in mismatch. Range 0-2 mm.
    """

    name: ClassVar[str] = "leg_tolerance"
    summary: ClassVar[str] = "four-bar link lengths off by a manufacturing tolerance"

    mm: float = 0.3
    seed: int = 0

    def __post_init__(self) -> None:
        check_range(self.name, "mm", self.mm, 0.0, 2.0, "mm")
        if is_concrete(self.seed) and int(self.seed) < 0:
            raise ScenarioError(f"leg_tolerance: seed={self.seed!r} must be >= 0")

    def edit_model(self, fields: Fields, robot: RobotIndex) -> None:
        xp = fields.xp
        sites = list(robot.loop_sites)
        if not sites:
            raise ScenarioError("leg_tolerance: the model has no site-based loop closures")
        table = xp.asarray(tolerance_patterns(len(sites)))
        pattern = table[xp.asarray(self.seed) % N_TOLERANCE_PATTERNS]
        fields.at_add("site_pos", sites, pattern * (xp.asarray(self.mm) * 1e-3))
