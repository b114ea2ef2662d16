"""Domain randomization, MuJoCo Playground style, from the same scenario definitions.

A randomization is a list of :class:`Uniform` items: a scenario, some of its numeric
parameters drawn uniformly from ranges, applied to a share ``probability`` of the envs.
:func:`domain_randomize` vmaps the scenarios' own ``edit_model`` over a batch of keys and
returns a batched ``mjx.Model`` and the ``in_axes`` tree naming the randomized fields, which
is what Brax's ``ppo.train(randomization_fn=...)`` (``DomainRandomizationVmapWrapper``) takes::

    from scorpion_mjx import scenarios as sc
    env = make_env("mjx")
    fn = sc.randomization_fn(sc.DEFAULT_RANDOMIZATION, sc.RobotIndex.of(env.mj_model))
    ppo.train(environment=env, randomization_fn=fn, ...)

The draws are a function of uniforms in [0, 1) (:func:`scenarios_from_uniforms`), written
once for NumPy and JAX as ``task.start_pose`` is: :func:`sample` draws the same distribution
with a NumPy Generator for C MuJoCo, and :func:`uniforms_for` gives the uniforms a JAX key
maps to, so a C model can be built with exactly one env's parameters (the tests compare the
two field by field).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from scorpion_mjx.scenarios.base import Scenario, ScenarioError
from scorpion_mjx.scenarios.body import LegTolerance, Payload
from scorpion_mjx.scenarios.faults import LostFoot, WeakMotor
from scorpion_mjx.scenarios.fields import JaxFields, RobotIndex
from scorpion_mjx.scenarios.world import Friction, Slope


@dataclasses.dataclass(frozen=True)
class Uniform:
    """``scenario`` with each parameter in ``ranges`` drawn uniformly from (low, high),
    applied to a share ``probability`` of the envs (the others keep the model as it is).

    Integer parameters (an ``int`` default, e.g. a seed) are drawn as whole numbers in
    [low, high]. The scenario's other parameters stay as given.
    """

    scenario: Scenario
    ranges: Mapping[str, tuple[float, float]] = dataclasses.field(default_factory=dict)
    probability: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.scenario, Scenario) or len(self.scenario.parts()) != 1:
            raise ScenarioError(
                f"Uniform: expected one (non-composite) Scenario, got {self.scenario!r}"
            )
        if not 0.0 <= float(self.probability) <= 1.0:
            raise ScenarioError(f"Uniform: probability={self.probability!r} is outside [0, 1]")
        known = {f.name: f for f in dataclasses.fields(self.scenario)}
        for param, bounds in self.ranges.items():
            if param not in known:
                raise ScenarioError(
                    f"Uniform: {self.scenario.name} has no parameter {param!r}; it takes "
                    f"{sorted(known)}"
                )
            default = getattr(self.scenario, param)
            if isinstance(default, bool) or not isinstance(default, int | float):
                raise ScenarioError(
                    f"Uniform: {self.scenario.name}.{param} is not a number "
                    f"({default!r}): only numeric parameters can be drawn"
                )
            lo, hi = (float(b) for b in bounds)
            if not lo <= hi:
                raise ScenarioError(f"Uniform: {self.scenario.name}.{param} range ({lo}, {hi})")
            # Both ends must be valid values of the parameter (the scenario checks them).
            dataclasses.replace(self.scenario, **{param: type(default)(lo)})
            dataclasses.replace(self.scenario, **{param: type(default)(hi)})

    @property
    def size(self) -> int:
        """Uniforms this item consumes: one per range, one for the coin if probability < 1."""
        return len(self.ranges) + (1 if self.probability < 1.0 else 0)

    def draw(self, u: Any, xp: Any) -> tuple[Scenario, Any]:
        """(scenario with drawn parameters, applied?) from ``size`` uniforms ``u``."""
        params = {}
        for k, (param, (lo, hi)) in enumerate(self.ranges.items()):
            if isinstance(getattr(self.scenario, param), int):
                value = xp.floor(lo + u[k] * (hi - lo + 1))
                value = xp.minimum(value, hi)
                params[param] = value.astype(int) if hasattr(value, "astype") else int(value)
            else:
                params[param] = lo + u[k] * (hi - lo)
        applied = u[len(self.ranges)] < self.probability if self.probability < 1.0 else True
        return _replace_unchecked(self.scenario, params), applied


def _replace_unchecked(s: Scenario, params: dict[str, Any]) -> Scenario:
    """``dataclasses.replace`` without ``__post_init__``: the ranges were checked at their
    ends by ``Uniform`` and drawn values may be tracers."""
    out = dataclasses.replace(s)
    for k, v in params.items():
        object.__setattr__(out, k, v)
    return out


def total_size(spec: Sequence[Uniform]) -> int:
    return sum(item.size for item in spec)


def scenarios_from_uniforms(spec: Sequence[Uniform], u: np.ndarray) -> list[Scenario]:
    """The concrete scenarios of one env for uniforms ``u`` (NumPy; those applied only)."""
    u = np.asarray(u, dtype=np.float64)
    if u.shape != (total_size(spec),):
        raise ScenarioError(f"expected {total_size(spec)} uniforms, got shape {u.shape}")
    out, start = [], 0
    for item in spec:
        s, applied = item.draw(u[start : start + item.size], np)
        start += item.size
        if bool(applied):
            out.append(_concrete(s))
    return out


def _concrete(s: Scenario) -> Scenario:
    values = {}
    for f in dataclasses.fields(s):
        v = getattr(s, f.name)
        if isinstance(v, np.generic | np.ndarray):
            v = v.item()
        values[f.name] = v
    return type(s)(**values)  # re-checked


def sample(spec: Sequence[Uniform], rng: np.random.Generator) -> list[Scenario]:
    """One env's scenarios drawn with a NumPy Generator (for C MuJoCo)."""
    return scenarios_from_uniforms(spec, rng.uniform(size=total_size(spec)))


def uniforms_for(spec: Sequence[Uniform], key: Any) -> Any:
    """The uniforms a JAX key maps to in :func:`domain_randomize`."""
    import jax

    return jax.random.uniform(key, (total_size(spec),))


def edit_fields(fields: Any, spec: Sequence[Uniform], u: Any, robot: RobotIndex) -> None:
    """Apply ``spec`` drawn from uniforms ``u`` to ``fields`` (JAX or NumPy)."""
    xp = fields.xp
    start = 0
    for item in spec:
        s, applied = item.draw(u[start : start + item.size], xp)
        start += item.size
        if item.probability >= 1.0:
            s.edit_model(fields, robot)
            continue
        scratch = JaxFields(fields._model) if isinstance(fields, JaxFields) else None
        if scratch is None:
            if bool(applied):
                s.edit_model(fields, robot)
            continue
        scratch._updates = fields.updates()
        s.edit_model(scratch, robot)
        for name in scratch.changed:
            new, old = scratch.get(name), fields.get(name)
            if new is not old:
                fields.set(name, xp.where(applied, new, old))


def domain_randomize(
    mjx_model: Any, rng: Any, spec: Sequence[Uniform], robot: RobotIndex
) -> tuple[Any, Any]:
    """A batched ``mjx.Model`` (one per key in ``rng``, shape (n, 2)) and its ``in_axes``."""
    import jax

    if not spec:
        raise ScenarioError("domain_randomize: the randomization is empty")

    def one(key: Any) -> dict[str, Any]:
        fields = JaxFields(mjx_model)
        edit_fields(fields, spec, uniforms_for(spec, key), robot)
        return fields.updates()

    updates = jax.vmap(one)(rng)
    in_axes = jax.tree_util.tree_map(lambda _: None, mjx_model)
    in_axes = in_axes.tree_replace({name: 0 for name in updates})
    return mjx_model.tree_replace(updates), in_axes


def randomization_fn(
    spec: Sequence[Uniform], robot: RobotIndex
) -> Callable[[Any, Any], tuple[Any, Any]]:
    """``fn(sys, rng)`` for Brax's ``ppo.train(randomization_fn=...)``."""

    def fn(sys: Any, rng: Any) -> tuple[Any, Any]:
        return domain_randomize(sys, rng, spec, robot)

    return fn


#: The range the physics must stay valid over (docs/physics_validity.md): friction 0.2-1.5,
#: slopes to 15 deg in any direction, payloads to 0.5 kg anywhere on the shell, link
#: tolerances to 0.3 mm, and in some envs a weak motor or a lost foot. Terrain needs its
#: model variant and is randomized separately (``Uniform(Rough(build_height_cm=3), ...)``).
DEFAULT_RANDOMIZATION: tuple[Uniform, ...] = (
    Uniform(Friction(), {"mu": (0.2, 1.5)}),
    Uniform(Slope(frame="world"), {"degrees": (0.0, 15.0), "azimuth_deg": (-180.0, 180.0)}),
    Uniform(
        Payload(pos_m=(0.0, 0.0, 0.03)),
        {"mass_kg": (0.0, 0.5)},
    ),
    Uniform(LegTolerance(), {"mm": (0.0, 0.3), "seed": (0, 63)}),
    Uniform(WeakMotor(side="left"), {"factor": (0.3, 1.0)}, probability=0.15),
    Uniform(WeakMotor(side="right"), {"factor": (0.3, 1.0)}, probability=0.15),
    *(
        Uniform(LostFoot(legs=(f"{side}_leg{i}",)), probability=0.04)
        for side in ("left", "right")
        for i in range(4)
    ),
)
