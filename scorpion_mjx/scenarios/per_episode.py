"""Named randomizations, drawn afresh for every episode inside the JAX env.

Brax's ``ppo.train(randomization_fn=...)`` (MuJoCo Playground's convention,
:func:`~scorpion_mjx.scenarios.randomize.domain_randomize`) draws one model per env when the
run starts and keeps it for the whole run: 8,192 envs see 8,192 worlds. The issue asks for
the scenarios "randomized per episode", and the env can do that cheaply: at every reset it
draws the few uniforms of a :class:`Randomization` into ``info["scenario"]["u"]`` (one float
per range or coin), and every step rebuilds that env's model fields from them with the same
``edit_fields`` ``domain_randomize`` uses, before the physics step (the fields are small
arrays: friction per geom, gravity, masses, gains, margins). The training wrapper's auto-reset
already restarts ``info["scenario"]`` from a fresh reset when an episode ends, so each new
episode gets a new draw. The sensing and control scenarios (observation noise, latency, yaw
drift) are drawn from the same uniforms and applied through their own ``control`` /
``sense_pose`` / ``sense_obs`` hooks, so no scenario is written twice.

What cannot be drawn per env in one batch: which terrain exists (a heightfield is a model
variant compiled once; its height scale is a field, see ``ROUGH_TERRAIN``), the latency's
buffer length (a shape; the coin decides per episode whether one step of latency applies),
and scenarios whose fields depend on the start (``Slope(frame="target")``; the world-frame
slope with a random azimuth covers every direction).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

from scorpion_mjx.scenarios.base import CONTROL_ORDER, Scenario, ScenarioError
from scorpion_mjx.scenarios.faults import LostFoot, MotorDeadband, WeakMotor
from scorpion_mjx.scenarios.fields import JaxFields, RobotIndex
from scorpion_mjx.scenarios.randomize import (
    DEFAULT_RANDOMIZATION,
    Uniform,
    edit_fields,
    total_size,
    uniforms_for,
)
from scorpion_mjx.scenarios.signals import ActionLatency, ObservationNoise, YawDrift
from scorpion_mjx.scenarios.terrain import Rough


def _touches_model(s: Scenario) -> bool:
    return type(s).edit_model is not Scenario.edit_model


def _touches_signals(s: Scenario) -> bool:
    base = Scenario
    t = type(s)
    return (
        t.control is not base.control
        or t.sense_pose is not base.sense_pose
        or t.sense_obs is not base.sense_obs
    )


@dataclasses.dataclass(frozen=True)
class Randomization:
    """A named list of :class:`Uniform` items, drawn per episode by the JAX env.

    Items that edit model fields need per-env models (``backend="mjx"``); items with a
    terrain need the env built on that terrain variant (the env does it); sensing and control
    items run on either backend.
    """

    name: str
    items: tuple[Uniform, ...]
    summary: str = ""

    def __post_init__(self) -> None:
        if not self.items:
            raise ScenarioError(f"randomization {self.name!r} is empty")
        for item in self.items:
            if not isinstance(item, Uniform):
                raise ScenarioError(f"randomization {self.name!r}: {item!r} is not a Uniform")
            s = item.scenario
            if s.has_episode_model:
                raise ScenarioError(
                    f"randomization {self.name!r}: {s.label()} sets fields from the episode's "
                    "start, which a per-episode draw cannot combine with; use a world-frame "
                    "slope with a random azimuth (Slope(frame='world'))"
                )
        kinds = [item.scenario.name for item in self.items]
        if sum(item.scenario.terrain() is not None for item in self.items) > 1:
            raise ScenarioError(f"randomization {self.name!r}: more than one terrain")
        for item in self.items:
            s = item.scenario
            if _touches_signals(s) and kinds.count(s.name) > 1:
                raise ScenarioError(
                    f"randomization {self.name!r}: more than one {s.name} item (its control "
                    "path keeps one state per kind)"
                )

    @property
    def size(self) -> int:
        """Uniforms drawn per episode."""
        return total_size(self.items)

    @property
    def model_items(self) -> tuple[Uniform, ...]:
        return tuple(i for i in self.items if _touches_model(i.scenario))

    @property
    def edits_model(self) -> bool:
        """Whether any item changes model fields (which needs ``backend="mjx"``)."""
        return bool(self.model_items)

    @property
    def terrain(self) -> Scenario | None:
        """The terrain scenario whose variant the env must be built on, if any."""
        for item in self.items:
            if item.scenario.terrain() is not None:
                return item.scenario
        return None

    def describe(self) -> dict[str, Any]:
        """Every item with its ranges and share of episodes, for config.json and metadata:
        the run's record keeps what was drawn even if the named definition changes later."""
        return {
            "name": self.name,
            "summary": self.summary,
            "per": "episode",
            "items": [
                {
                    "scenario": item.scenario.label(),
                    "ranges": {k: [float(a), float(b)] for k, (a, b) in item.ranges.items()},
                    "probability": float(item.probability),
                }
                for item in self.items
            ],
        }


class EpisodeRandomizer:
    """Draw a :class:`Randomization` for one env and apply it (vmap it for a batch).

    ``draw(key)`` gives the episode's uniforms; ``model_updates(model, u)`` the model fields
    they set; ``controls`` / ``pose`` / ``observation`` the sensing and control items, each
    applied only where its coin says so. Latency acts first on the command (as in
    :func:`~scorpion_mjx.scenarios.base.compose`).
    """

    def __init__(self, randomization: Randomization, robot: RobotIndex, obs_size: int) -> None:
        self.randomization = randomization
        self.robot = robot
        self.obs_size = int(obs_size)
        self._spans: list[tuple[int, Uniform]] = []
        start = 0
        for item in randomization.items:
            self._spans.append((start, item))
            start += item.size
        signals = [(a, i) for a, i in self._spans if _touches_signals(i.scenario)]
        signals.sort(key=lambda ai: (CONTROL_ORDER.get(ai[1].scenario.name, 100), ai[0]))
        base = Scenario
        self._controls = [ai for ai in signals if type(ai[1].scenario).control is not base.control]
        self._poses = [
            ai for ai in signals if type(ai[1].scenario).sense_pose is not base.sense_pose
        ]
        self._noisy = [ai for ai in signals if ai[1].scenario.noise_size(self.obs_size) > 0]
        self.noise_size = sum(i.scenario.noise_size(self.obs_size) for _, i in self._noisy)

    @property
    def has_signals(self) -> bool:
        return bool(self._controls or self._poses or self._noisy)

    def draw(self, key: Any) -> Any:
        return uniforms_for(self.randomization.items, key)

    def _scenario(self, start: int, item: Uniform, u: Any, xp: Any) -> tuple[Scenario, Any]:
        return item.draw(u[start : start + item.size], xp)

    def model_updates(self, mjx_model: Any, u: Any) -> dict[str, Any]:
        """The ``mjx.Model`` fields this env's draw sets (empty without model items)."""
        items = self.randomization.model_items
        if not items:
            return {}
        # The full item list keeps each item's uniforms where ``draw`` put them.
        fields = JaxFields(mjx_model)
        edit_fields(fields, self.randomization.items, u, self.robot)
        return fields.updates()

    def init(self, neutral_ctrl: Any, xp: Any) -> dict[str, Any]:
        """The control path's state at a reset (one entry per control item)."""
        return {
            item.scenario.name: dict(item.scenario.init_carry(neutral_ctrl, xp))
            for _, item in self._controls
        }

    def controls(
        self, carry: dict[str, Any], u: Any, ctrl: Any, dt: float, xp: Any
    ) -> tuple[dict[str, Any], Any]:
        carry = dict(carry)
        for start, item in self._controls:
            s, on = self._scenario(start, item, u, xp)
            carry[s.name], out = s.control(carry[s.name], ctrl, self.robot, dt, xp)
            ctrl = xp.where(on, out, ctrl)
        return carry, ctrl

    def pose(self, u: Any, pos: Any, quat: Any, time: Any, xp: Any) -> tuple[Any, Any]:
        for start, item in self._poses:
            s, on = self._scenario(start, item, u, xp)
            p2, q2 = s.sense_pose(pos, quat, time, xp)
            pos, quat = xp.where(on, p2, pos), xp.where(on, q2, quat)
        return pos, quat

    def observation(self, u: Any, obs: Any, normals: Any, xp: Any) -> Any:
        offset = 0
        for start, item in self._noisy:
            s, on = self._scenario(start, item, u, xp)
            n = s.noise_size(self.obs_size)
            obs = xp.where(on, s.sense_obs(obs, normals[..., offset : offset + n], xp), obs)
            offset += n
        return obs


#: Sensing and control, per episode: observation noise up to sigma 0.03 (the table's 0.02 is
#: inside), one control step of latency in half the episodes, a heading estimate drifting at
#: up to 0.5 deg/s either way (an uncompensated MEMS gyro's bias).
SENSING_RANDOMIZATION: tuple[Uniform, ...] = (
    Uniform(ObservationNoise(), {"sigma": (0.0, 0.03)}),
    Uniform(ActionLatency(steps=1), probability=0.5),
    Uniform(YawDrift(), {"deg_per_s": (-0.5, 0.5)}),
)

#: Rough ground compiled 3 cm deep, each episode's depth drawn in 0.01-3 cm (the table's
#: 2 cm inside). Only the MJX JAX implementation can scale it per env: MuJoCo Warp does not
#: batch ``hfield_data`` (mujoco-mjx's ``_BATCH_DIM`` table), so the env refuses it there.
ROUGH_TERRAIN: tuple[Uniform, ...] = (
    Uniform(Rough(height_cm=3.0, build_height_cm=3.0), {"height_cm": (0.01, 3.0)}),
)

#: The steepest slope ``CLIMBABLE_RANDOMIZATION`` draws (deg): past what the mechanism climbs.
#: The heading baseline reaches 24 / 25 at 5 deg uphill and 6 / 25 at 7.5 deg
#: (docs/evaluation_scenarios.md), so slopes to 15 deg put a third of the episodes where
#: reaching the waypoint is not possible for any controller; 8 deg keeps the table's 5 deg
#: inside with a margin.
CLIMBABLE_SLOPE_DEG = 8.0


def _climbable(items: tuple[Uniform, ...]) -> tuple[Uniform, ...]:
    out = []
    for item in items:
        if item.scenario.name == "slope":
            ranges = dict(item.ranges, degrees=(0.0, CLIMBABLE_SLOPE_DEG))
            item = dataclasses.replace(item, ranges=ranges)
        out.append(item)
    return tuple(out)


#: ``robust`` with slopes to ``CLIMBABLE_SLOPE_DEG`` only: every drawn world is one the
#: waypoint can be reached in (the physics is still checked over the full 15 deg).
CLIMBABLE_RANDOMIZATION: tuple[Uniform, ...] = _climbable(
    DEFAULT_RANDOMIZATION + SENSING_RANDOMIZATION
)

#: Shares of episodes with a drive fault in ``FAULTS_RANDOMIZATION`` (see there).
FAULTS_WEAK_MOTOR_PROBABILITY = 0.25
FAULTS_LOST_FOOT_PROBABILITY = 0.06
FAULTS_DEADBAND_PROBABILITY = 0.2
#: The widest dead band drawn (rad/s of crank speed; the table's row is 1.0 on one side).
FAULTS_DEADBAND_RAD_S = 1.2


def _more_faults(items: tuple[Uniform, ...]) -> tuple[Uniform, ...]:
    out = []
    for item in items:
        if isinstance(item.scenario, WeakMotor):
            item = dataclasses.replace(item, probability=FAULTS_WEAK_MOTOR_PROBABILITY)
        elif isinstance(item.scenario, LostFoot):
            item = dataclasses.replace(item, probability=FAULTS_LOST_FOOT_PROBABILITY)
        out.append(item)
    dead = MotorDeadband(side="both")
    band = {"rad_s": (0.0, FAULTS_DEADBAND_RAD_S)}
    out.append(Uniform(dead, band, probability=FAULTS_DEADBAND_PROBABILITY))
    return tuple(out)


#: ``robust_climbable`` with more drive faults: a weak motor in 25 % of the episodes per side
#: (15 % before), each foot lost in 6 % (4 %), and a dead band of 0-1.2 rad/s on both motors
#: in 20 %. Why: the policy trained on ``robust_climbable`` reaches the waypoint's
#: neighbourhood under a weak motor or a lost foot and then stops 6-13 cm short, commanding
#: the motors at 0-8 % of full speed, where the weakened drive does not move the legs
#: (docs/training.md, "Faults that stall the approach"). Small commands that move the robot
#: only in the nominal world are what a dead band punishes in every world. Measured (that
#: policy fine-tuned under this on a CPU, 2026-12-18): the 5 deg climb and traverse went to
#: 25 / 25 and the 10 deg climb to 19 / 25, but the stall stayed (weak motor 2 / 25).
FAULTS_RANDOMIZATION: tuple[Uniform, ...] = _more_faults(CLIMBABLE_RANDOMIZATION)

#: Every named randomization (``TrainConfig.randomization``, ``make_env(randomization=)``).
RANDOMIZATIONS: dict[str, Randomization] = {
    r.name: r
    for r in (
        Randomization(
            "default",
            DEFAULT_RANDOMIZATION,
            "model fields: friction 0.2-1.5, slope 0-15 deg any direction, payload 0-0.5 kg, "
            "link tolerance 0-0.3 mm, a weak motor (x0.3-1) or a lost foot in a few episodes",
        ),
        Randomization(
            "sensing",
            SENSING_RANDOMIZATION,
            "observation noise sigma 0-0.03, 1 step of latency in half the episodes, yaw drift "
            "+-0.5 deg/s",
        ),
        Randomization(
            "robust",
            DEFAULT_RANDOMIZATION + SENSING_RANDOMIZATION,
            "default + sensing, on the flat floor (fields MuJoCo Warp batches per env)",
        ),
        Randomization(
            "robust_climbable",
            CLIMBABLE_RANDOMIZATION,
            f"robust with slopes 0-{CLIMBABLE_SLOPE_DEG:g} deg (what the mechanism can climb)",
        ),
        Randomization(
            "robust_faults",
            FAULTS_RANDOMIZATION,
            "robust_climbable with a weak motor in 25 % of episodes per side, each foot lost "
            "in 6 %, and a 0-1.2 rad/s dead band on both motors in 20 %",
        ),
        Randomization(
            "robust_terrain",
            DEFAULT_RANDOMIZATION + SENSING_RANDOMIZATION + ROUGH_TERRAIN,
            "robust on rough ground 0.01-3 cm deep (MJX JAX implementation only)",
        ),
    )
}


def get_randomization(spec: Randomization | str | None) -> Randomization | None:
    """A :class:`Randomization` by name (or as given); None stays None."""
    if spec is None or isinstance(spec, Randomization):
        return spec
    if not isinstance(spec, str):
        raise ScenarioError(f"expected a randomization name, got {spec!r}")
    try:
        return RANDOMIZATIONS[spec]
    except KeyError:
        raise ScenarioError(
            f"unknown randomization {spec!r}; expected one of {sorted(RANDOMIZATIONS)}"
        ) from None


def randomization_names() -> Sequence[str]:
    return tuple(RANDOMIZATIONS)
