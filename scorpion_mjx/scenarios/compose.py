"""Composition: several scenarios at once, in an order that does not depend on how they were
listed.

Every member's model edits touch fields no other kind of scenario touches, or add/multiply
(which commute), so applying them in any order gives the same model; :func:`compose` still
sorts the members into one canonical order (the control path needs one: latency first, then
the drive's faults), and refuses two of the same kind (say which one wins instead: two
frictions contradict each other) and two terrains.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

from scorpion_mjx.scenarios.base import EpisodeStart, Scenario, ScenarioError
from scorpion_mjx.scenarios.fields import Fields, RobotIndex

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
