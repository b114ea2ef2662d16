"""Apply a scenario to C MuJoCo models: load the scene (or its terrain variant) and edit it.

Used by the C MuJoCo replay, the Gymnasium env and both backends of the JAX env (the MJX
backend edits the C model before ``mjx.put_model``, so a fixed scenario costs nothing per
step). Per-env randomization of an ``mjx.Model`` is :mod:`scorpion_mjx.scenarios.randomize`.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import mujoco

from scorpion_mjx.scenarios.base import EpisodeStart, Scenario, ScenarioError
from scorpion_mjx.scenarios.fields import JaxFields, NumpyFields, RobotIndex
from scorpion_mjx.scenarios.terrain import terrain_model


def _parts(scenario: Scenario | Iterable[Scenario] | None) -> list[Scenario]:
    """The single scenarios to apply; the nominal one (a bare ``Scenario``) edits nothing."""
    if scenario is None:
        return []
    if isinstance(scenario, Scenario):
        return [p for p in scenario.parts() if type(p) is not Scenario]
    out: list[Scenario] = []
    for s in scenario:
        if not isinstance(s, Scenario):
            raise ScenarioError(f"{s!r} is not a Scenario")
        out.extend(s.parts())
    return out


def load_mj_model(
    model_path: str | os.PathLike,
    scenario: Scenario | Iterable[Scenario] | None = None,
    textures: bool = True,
) -> mujoco.MjModel:
    """The scene at ``model_path`` (its terrain variant if the scenario has terrain), with
    the scenario's model edits applied; ``textures=False``: without the render-only
    textures (``terrain.without_textures``), the same physics in a fraction of the memory."""
    path = Path(model_path)
    if not path.exists():
        raise FileNotFoundError(f"model file not found: {path}")
    parts = _parts(scenario)
    terrains = [t for t in (p.terrain() for p in parts) if t is not None]
    if len(terrains) > 1:
        raise ScenarioError("more than one terrain in the scenario; choose one")
    if terrains or not textures:
        m = terrain_model(path, terrains[0] if terrains else None, textures=textures)
    else:
        m = mujoco.MjModel.from_xml_path(str(path))
    apply_to_mj_model(m, parts)
    return m


def apply_to_mj_model(
    m: mujoco.MjModel,
    scenario: Scenario | Iterable[Scenario] | None,
    robot: RobotIndex | None = None,
) -> set[str]:
    """Edit ``m`` in place with the scenario's model edits; returns the fields changed.

    Terrain must already be in ``m`` (see :func:`load_mj_model`)."""
    parts = _parts(scenario)
    if not parts:  # nominal: nothing to edit (and no robot interface to ask the model for)
        return set()
    robot = robot if robot is not None else RobotIndex.of(m)
    fields = NumpyFields(m)
    for p in parts:
        if p.terrain() is not None and robot.terrain_geom is None:
            raise ScenarioError(
                f"{p.label()}: needs its terrain variant of the model (load it with "
                "scenarios.load_mj_model)"
            )
        p.edit_model(fields, robot)
    return fields.changed


def apply_episode_to_mj_model(
    m: mujoco.MjModel,
    scenario: Scenario | Iterable[Scenario] | None,
    start: EpisodeStart,
    robot: RobotIndex | None = None,
) -> set[str]:
    """Set the fields that depend on the episode's start (a slope towards the waypoint).

    Episode edits set their fields outright, so calling this at every reset needs no undo."""
    parts = [p for p in _parts(scenario) if p.has_episode_model]
    if not parts:
        return set()
    robot = robot if robot is not None else RobotIndex.of(m)
    fields = NumpyFields(m)
    for p in parts:
        p.episode_model(fields, robot, start)
    return fields.changed


def episode_updates(
    mjx_model: Any, scenario: Scenario, start: EpisodeStart, robot: RobotIndex
) -> dict[str, Any]:
    """The ``mjx.Model`` field updates of the episode-dependent edits (JAX, vmappable):
    the MJX env keeps them in ``State.info`` and applies them in every step."""
    fields = JaxFields(mjx_model)
    for p in scenario.parts():
        if p.has_episode_model:
            p.episode_model(fields, robot, start)
    return fields.updates()
