"""ROS transmissions -> MuJoCo actuators (velocity / position / motor)."""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass

from scorpion_mjx.urdf2mjcf.config import ConversionConfig
from scorpion_mjx.urdf2mjcf.errors import Issues, URDFConversionError
from scorpion_mjx.urdf2mjcf.model import RobotSpec
from scorpion_mjx.urdf2mjcf.parsing import ParsedURDF

#: URDF joint types a (single-dof) MuJoCo joint actuator can drive.
ACTUATED_TYPES = ("revolute", "continuous", "prismatic")

_FALLBACK_GAINS = {"velocity": {"kv": 1.0}, "position": {"kp": 10.0, "kv": 0.0}, "effort": {}}
_MJCF_TAG = {"velocity": "velocity", "position": "position", "effort": "motor"}


@dataclass
class ActuatorSpec:
    """One actuator, ready to write: ``tag`` is the MJCF element, ``attrs`` its numbers."""

    name: str
    tag: str
    joint: str
    interface: str
    ctrlrange: tuple[float, float]
    forcerange: tuple[float, float] | None
    gains: dict[str, float]  # kp / kv / gear


def gains_for(cfg: ConversionConfig, name: str, interface: str) -> dict[str, float]:
    """Merge gains: built-in fallback < interface type < globs (sorted) < exact name."""
    g = dict(_FALLBACK_GAINS[interface])
    table = cfg.actuator_gains
    if interface in table:
        g.update(table[interface])
    for pat in sorted(table):
        if pat not in _FALLBACK_GAINS and pat != name and fnmatch.fnmatchcase(name, pat):
            g.update(table[pat])
    if name in table:
        g.update(table[name])
    return {k: float(v) for k, v in g.items()}


def build_actuators(
    urdf: ParsedURDF, cfg: ConversionConfig, robot: RobotSpec, issues: Issues
) -> list[ActuatorSpec]:
    """One actuator per transmission whose joint can carry it; each other transmission is a
    warning (MuJoCo's import ignores transmissions), or an error in strict mode."""
    out: list[ActuatorSpec] = []
    for t in urdf.transmissions:
        try:
            out.append(_actuator(t, urdf, cfg, robot))
        except URDFConversionError as e:
            issues.lenient(str(e), "skipped: no actuator for it")
    return out


def _actuator(t, urdf: ParsedURDF, cfg: ConversionConfig, robot: RobotSpec) -> ActuatorSpec:
    j = urdf.joints[t.joint]
    w = f"transmission '{t.name}' (joint '{t.joint}')"
    if j.type not in ACTUATED_TYPES:
        raise URDFConversionError(f"{w}: cannot actuate a {j.type} joint")
    lim = j.limit
    effort = lim.effort if lim is not None else None
    velocity = lim.velocity if lim is not None else None

    def need(value, what: str) -> float:
        if value is None or not value > 0:
            raise URDFConversionError(
                f"{w}: the joint needs a positive <limit {what}=...> for this actuator"
            )
        return float(value)

    gains = gains_for(cfg, t.actuator, t.interface)
    if t.interface == "velocity":
        v = need(velocity, "velocity")
        e = need(effort, "effort")
        return ActuatorSpec(
            t.actuator,
            "velocity",
            t.joint,
            t.interface,
            (-v, v),
            (-e, e),
            {"kv": gains.get("kv", 1.0)},
        )
    if t.interface == "position":
        spec = robot.joint(t.joint)
        if spec is None or spec.range is None:
            raise URDFConversionError(
                f"{w}: a position actuator needs a joint with limits "
                "(<limit lower < upper>), not a continuous or unlimited one"
            )
        e = need(effort, "effort")
        return ActuatorSpec(
            t.actuator,
            "position",
            t.joint,
            t.interface,
            spec.range,
            (-e, e),
            {"kp": gains.get("kp", 10.0), "kv": gains.get("kv", 0.0)},
        )
    e = need(effort, "effort")
    return ActuatorSpec(
        t.actuator, "motor", t.joint, t.interface, (-e, e), None, {"gear": t.reduction}
    )
