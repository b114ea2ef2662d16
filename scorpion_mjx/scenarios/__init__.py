"""Scenarios: one definition of each change of the world, applied the same way by every engine.

A scenario is a frozen dataclass with physical parameters (friction coefficient, slope in
degrees, payload in kg, a motor at a fraction of its speed and torque, noise sigma, latency in
control steps, ...). The defaults are the severity stated in the scenario table
(``docs/scenarios.md``). Scenarios compose with ``+``. The same object is taken by:

- the C MuJoCo replay and the Gymnasium env: ``ReplayEnv(scenario=...)``,
  ``ScorpionNavEnv(scenario=...)``;
- the JAX env on either backend: ``make_env(..., scenario=...)`` (a fixed scenario for all
  envs: the C model is edited before ``mjx.put_model``);
- per-env domain randomization of the MJX model: :func:`domain_randomize` /
  :func:`randomization_fn` (Brax's ``ppo.train(randomization_fn=...)``, one draw per env for
  a whole run);
- per-episode randomization inside the JAX env, by name: ``make_env(randomization="robust")``
  (:data:`RANDOMIZATIONS`, :mod:`scorpion_mjx.scenarios.per_episode`; what training uses).

Example::

    from scorpion_mjx import scenarios as sc
    from scorpion_mjx.replay import ReplayEnv

    s = sc.get("friction")                        # the preset: Friction(mu=0.3)
    s = sc.Friction(mu=0.5) + sc.ActionLatency(steps=1)
    s = sc.parse("slope:degrees=10:direction=down+noise")
    env = ReplayEnv(scenario=s)                   # C MuJoCo, the paper's task
    obs = env.reset(start_xy_cm=(50, 50), yaw=0.0)
    obs, reward, done, info = env.step([1.0, 1.0, 0.0])

    m = sc.load_mj_model(scene_path(), s)         # a plain mujoco.MjModel with s applied
    for name, preset in sc.PRESETS.items(): ...   # the table's rows

    import jax
    from mujoco import mjx
    robot = sc.RobotIndex.of(m)
    batched, in_axes = sc.domain_randomize(
        mjx.put_model(m), jax.random.split(jax.random.PRNGKey(0), 1024),
        sc.DEFAULT_RANDOMIZATION, robot)

Where each acts:

- model fields (``edit_model``): :class:`Friction`, :class:`Slope` (gravity), :class:`Payload`,
  :class:`LegTolerance`, :class:`WeakMotor`, :class:`LostFoot`; terrain heights' scale;
- the episode's start (``episode_model``, at reset): :class:`Slope` relative to the heading or
  the waypoint;
- model variants (``terrain``): :class:`Rough`, :class:`StepField` (a heightfield floor);
- the control and sensing path (:class:`SignalPath`): :class:`ActionLatency`,
  :class:`MotorDeadband`, :class:`Backlash`, :class:`TailStuck`, :class:`ObservationNoise`,
  :class:`YawDrift`.

Bad parameters, unknown names and impossible combinations raise :class:`ScenarioError`.
"""

from scorpion_mjx.scenarios.apply import (
    apply_episode_to_mj_model,
    apply_to_mj_model,
    episode_updates,
    load_mj_model,
)
from scorpion_mjx.scenarios.base import Composite, EpisodeStart, Scenario, ScenarioError, compose
from scorpion_mjx.scenarios.body import LegTolerance, Payload
from scorpion_mjx.scenarios.faults import (
    Backlash,
    LostFoot,
    MotorDeadband,
    TailStuck,
    WeakMotor,
)
from scorpion_mjx.scenarios.fields import JaxFields, NumpyFields, RobotIndex
from scorpion_mjx.scenarios.per_episode import (
    RANDOMIZATIONS,
    EpisodeRandomizer,
    Randomization,
    get_randomization,
    randomization_names,
)
from scorpion_mjx.scenarios.randomize import (
    DEFAULT_RANDOMIZATION,
    Uniform,
    domain_randomize,
    randomization_fn,
    sample,
    scenarios_from_uniforms,
    uniforms_for,
)
from scorpion_mjx.scenarios.registry import KINDS, PRESETS, get, make, names, parse, parse_list
from scorpion_mjx.scenarios.signals import ActionLatency, ObservationNoise, SignalPath, YawDrift
from scorpion_mjx.scenarios.terrain import (
    Rough,
    StepField,
    TerrainSpec,
    terrain_model,
    without_textures,
)
from scorpion_mjx.scenarios.world import Friction, Slope

NOMINAL = Scenario()

__all__ = [
    "DEFAULT_RANDOMIZATION",
    "RANDOMIZATIONS",
    "EpisodeRandomizer",
    "Randomization",
    "get_randomization",
    "randomization_names",
    "KINDS",
    "NOMINAL",
    "PRESETS",
    "ActionLatency",
    "Backlash",
    "Composite",
    "EpisodeStart",
    "Friction",
    "JaxFields",
    "LegTolerance",
    "LostFoot",
    "MotorDeadband",
    "NumpyFields",
    "ObservationNoise",
    "Payload",
    "RobotIndex",
    "Rough",
    "Scenario",
    "ScenarioError",
    "SignalPath",
    "Slope",
    "StepField",
    "TailStuck",
    "TerrainSpec",
    "Uniform",
    "WeakMotor",
    "YawDrift",
    "apply_episode_to_mj_model",
    "apply_to_mj_model",
    "compose",
    "domain_randomize",
    "episode_updates",
    "get",
    "load_mj_model",
    "make",
    "names",
    "parse",
    "parse_list",
    "randomization_fn",
    "sample",
    "scenarios_from_uniforms",
    "terrain_model",
    "uniforms_for",
    "without_textures",
]
