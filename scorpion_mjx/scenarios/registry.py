"""Scenario names: every kind by its registry name, the stated severities of the scenario
table, and a parser for scenarios written on a command line.

Spelling (:func:`parse`): a preset name (``"friction"``, ``"slope_down"``,
``"lost_foot_right2"``), or a kind with parameters, ``"kind:param=value:param=value"``
(``"friction:mu=0.5"``, ``"slope:degrees=10:direction=across"``,
``"lost_foot:legs=left_leg0/right_leg3"``), and several joined by ``+``
(``"friction:mu=0.5+latency"``). Values are read as Python literals where they parse as one
(numbers), else as strings; a tuple parameter takes its items separated by ``/``
(``"payload:pos_m=0.05/0/0.03"``). A spelling has no commas, so a comma-separated list of
scenarios (:func:`parse_list`, ``evaluate.py --scenario a,b``) splits unambiguously.
"""

from __future__ import annotations

import ast
import dataclasses
import typing
from typing import Any

from scorpion_mjx.scenarios.base import Scenario, ScenarioError, compose
from scorpion_mjx.scenarios.body import LegTolerance, Payload
from scorpion_mjx.scenarios.faults import Backlash, LostFoot, MotorDeadband, TailStuck, WeakMotor
from scorpion_mjx.scenarios.signals import ActionLatency, ObservationNoise, YawDrift
from scorpion_mjx.scenarios.terrain import Rough, StepField
from scorpion_mjx.scenarios.world import Friction, Slope

#: Every kind of scenario by its registry name; its defaults are the stated severity.
KINDS: dict[str, type[Scenario]] = {
    cls.name: cls
    for cls in (
        Friction,
        Slope,
        Rough,
        StepField,
        Payload,
        LegTolerance,
        WeakMotor,
        MotorDeadband,
        Backlash,
        LostFoot,
        TailStuck,
        ObservationNoise,
        ActionLatency,
        YawDrift,
    )
}

#: The scenario table's rows: one stated severity per name (``evaluate.py --scenarios all``).
PRESETS: dict[str, Scenario] = {
    "nominal": Scenario(),
    "friction": Friction(mu=0.3),
    "friction_0.5": Friction(mu=0.5),
    "slope_up": Slope(degrees=5.0, direction="up"),
    "slope_up_10": Slope(degrees=10.0, direction="up"),
    "slope_down": Slope(degrees=5.0, direction="down"),
    "slope_across": Slope(degrees=5.0, direction="across"),
    "rough": Rough(height_cm=2.0),
    "steps": StepField(height_cm=1.5),
    "payload": Payload(mass_kg=0.4),
    "leg_tolerance": LegTolerance(mm=0.3),
    "lost_foot_left1": LostFoot(legs=("left_leg1",)),
    "lost_foot_right2": LostFoot(legs=("right_leg2",)),
    "weak_motor_left": WeakMotor(side="left", factor=0.5),
    "deadband": MotorDeadband(side="left", rad_s=1.0),
    "backlash": Backlash(side="left", play_deg=5.0),
    "tail_stuck": TailStuck(angle_rad=-0.105),
    "noise": ObservationNoise(sigma=0.02),
    "latency": ActionLatency(steps=1),
    "yaw_drift": YawDrift(deg_per_s=0.2),
}


def names() -> list[str]:
    """Every name :func:`get` accepts on its own: the presets, then the kinds not a preset."""
    return list(PRESETS) + [k for k in KINDS if k not in PRESETS]


def _convert(cls: type[Scenario], field: dataclasses.Field, text: str) -> Any:
    hint = typing.get_type_hints(cls).get(field.name)
    origin = typing.get_origin(hint)
    is_tuple = hint is tuple or origin is tuple
    if is_tuple:
        if "," in text:
            raise ScenarioError(
                f"{cls.name}: {field.name}={text!r}: separate tuple items with '/', not ','"
            )
        items = [t.strip() for t in text.split("/") if t.strip()]
        return tuple(_literal(t) for t in items)
    return _literal(text)


def _literal(text: str) -> Any:
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


def make(kind: str, **params: Any) -> Scenario:
    """A scenario of ``kind`` with ``params`` (the rest at their stated defaults)."""
    cls = KINDS.get(kind)
    if cls is None:
        raise ScenarioError(f"unknown scenario kind {kind!r}; known: {sorted(KINDS)}")
    known = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(params) - known)
    if unknown:
        raise ScenarioError(f"{kind}: unknown parameter(s) {unknown}; it takes {sorted(known)}")
    try:
        return cls(**params)
    except TypeError as exc:
        raise ScenarioError(f"{kind}: {exc}") from exc


def _parse_one(text: str) -> Scenario:
    text = text.strip()
    if not text:
        raise ScenarioError("empty scenario name")
    if text in PRESETS:
        return PRESETS[text]
    kind, *assignments = text.split(":")
    kind = kind.strip()
    if kind not in KINDS:
        raise ScenarioError(
            f"unknown scenario {kind!r}; known presets: {list(PRESETS)}; kinds: {list(KINDS)}"
        )
    cls = KINDS[kind]
    by_name = {f.name: f for f in dataclasses.fields(cls)}
    params: dict[str, Any] = {}
    for item in assignments:
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ScenarioError(f"{text!r}: expected param=value after ':', got {item!r}")
        if key not in by_name:
            raise ScenarioError(f"{kind}: unknown parameter {key!r}; it takes {sorted(by_name)}")
        params[key] = _convert(cls, by_name[key], value.strip())
    return make(kind, **params)


def parse(text: str) -> Scenario:
    """A scenario from its spelling (see the module docstring)."""
    if not isinstance(text, str):
        raise ScenarioError(f"parse: expected a string, got {type(text).__name__}")
    return compose(*(_parse_one(part) for part in text.split("+")))


def get(name: str | Scenario | None) -> Scenario:
    """``name`` as a scenario: a Scenario passes through, None is nominal, a string is parsed."""
    if name is None:
        return Scenario()
    if isinstance(name, Scenario):
        return name
    return parse(name)


def parse_list(text: str) -> list[Scenario]:
    """Scenarios from a comma-separated list of spellings; ``"all"`` = every preset."""
    if text.strip() == "all":
        return list(PRESETS.values())
    items = [t for t in (s.strip() for s in text.split(",")) if t]
    if not items:
        raise ScenarioError(f"no scenario in {text!r}")
    return [parse(t) for t in items]
