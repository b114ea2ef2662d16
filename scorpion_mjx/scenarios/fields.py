"""Model fields as one interface over a C ``mujoco.MjModel`` and an ``mjx.Model``.

A scenario edits fields through :class:`Fields` only, so the one edit runs on both engines:

- :class:`NumpyFields` writes into a ``mujoco.MjModel`` in place (C MuJoCo replay, Gymnasium
  env, the C backend, and the C model an MJX env is made from);
- :class:`JaxFields` collects functional updates of an ``mjx.Model`` (``tree_replace``), which
  ``jax.vmap`` turns into a batched model for per-env domain randomization, and names the
  fields it changed (the ``in_axes`` tree Brax's ``ppo.train(randomization_fn=...)`` takes).

:class:`RobotIndex` resolves, once from the C model's names, the ids the scenarios address
(floor and robot collision geoms, feet, motors, tail, base body, loop-closure sites).
"""

from __future__ import annotations

import dataclasses
import re
from typing import Any

import mujoco
import numpy as np

from scorpion_mjx.scenarios.errors import ScenarioError

BASE_BODY = "base"
#: Actuators of the two drive motors, by side.
MOTORS: dict[str, str] = {"left": "motor_left", "right": "motor_right"}
TAIL_ACTUATOR = "tail"
#: The heightfield geom of a terrain variant (``scenarios.terrain``).
TERRAIN_GEOM = "terrain"
#: The scene's floor plane (the converter names it so).
FLOOR_GEOM = "floor"
#: Foot collision geoms are named "<side>_leg<i>_collision".
_FOOT = re.compile(r"^(left|right)_leg(\d+)_collision$")


def _optional_id(m: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> int | None:
    i = mujoco.mj_name2id(m, kind, name)
    return int(i) if i >= 0 else None


def _get_path(obj: Any, name: str) -> Any:
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj


class Fields:
    """Read and update named model fields (``"geom_friction"``, ``"opt.gravity"``, ...)."""

    xp: Any

    def get(self, name: str) -> Any:
        raise NotImplementedError

    def has(self, name: str) -> bool:
        """Whether the model has the field (some exist in one engine only)."""
        raise NotImplementedError

    def set(self, name: str, value: Any) -> None:
        raise NotImplementedError

    # Index updates written once for both array modules.
    def at_set(self, name: str, index: Any, value: Any) -> None:
        self.set(name, _update(self.get(name), index, value, "set", self.xp))

    def at_mul(self, name: str, index: Any, factor: Any) -> None:
        self.set(name, _update(self.get(name), index, factor, "mul", self.xp))

    def at_add(self, name: str, index: Any, delta: Any) -> None:
        self.set(name, _update(self.get(name), index, delta, "add", self.xp))


def _index(index: Any) -> Any:
    """Lists in an index as integer arrays (JAX refuses list indices)."""
    if isinstance(index, list):
        return np.asarray(index, dtype=np.int64)
    if isinstance(index, tuple):
        return tuple(_index(i) for i in index)
    return index


def _update(array: Any, index: Any, value: Any, op: str, xp: Any) -> Any:
    index = _index(index)
    if xp is np:
        out = np.array(array, dtype=np.float64, copy=True)
        if op == "set":
            out[index] = value
        elif op == "mul":
            out[index] = out[index] * value
        else:
            out[index] = out[index] + value
        return out
    ref = array.at[index]
    return {"set": ref.set, "mul": ref.multiply, "add": ref.add}[op](value)


class NumpyFields(Fields):
    """Fields of a ``mujoco.MjModel``, written in place."""

    xp = np

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self.changed: set[str] = set()

    def get(self, name: str) -> Any:
        return np.array(_get_path(self.model, name), copy=True)

    def has(self, name: str) -> bool:
        try:
            _get_path(self.model, name)
        except AttributeError:
            return False
        return True

    def set(self, name: str, value: Any) -> None:
        target = _get_path(self.model, name)
        value = np.asarray(value)
        if not isinstance(target, np.ndarray):  # a scalar option such as opt.impratio
            if value.shape != ():
                raise ScenarioError(f"model field {name} is a scalar, got shape {value.shape}")
            parent, _, attr = name.rpartition(".")
            setattr(_get_path(self.model, parent) if parent else self.model, attr, float(value))
            self.changed.add(name)
            return
        if value.shape != np.shape(target):
            raise ScenarioError(
                f"model field {name}: new value has shape {value.shape}, expected "
                f"{np.shape(target)}"
            )
        target[...] = value
        self.changed.add(name)


class JaxFields(Fields):
    """Functional updates of an ``mjx.Model``; ``model()`` returns the updated model."""

    def __init__(self, model: Any) -> None:
        import jax.numpy as jnp

        self.xp = jnp
        self._model = model
        self._updates: dict[str, Any] = {}

    def get(self, name: str) -> Any:
        if name in self._updates:
            return self._updates[name]
        value = _get_path(self._model, name)
        if isinstance(value, np.ndarray):
            raise ScenarioError(
                f"model field {name} is static in this mjx.Model (a NumPy array, fixed at "
                "compile time): it cannot be randomized per env; apply the scenario to the C "
                "model before mjx.put_model instead (scenarios.apply_to_mj_model)"
            )
        return value

    def has(self, name: str) -> bool:
        try:
            _get_path(self._model, name)
        except AttributeError:
            return False
        return True

    def set(self, name: str, value: Any) -> None:
        old = self.get(name)
        value = self.xp.asarray(value, dtype=old.dtype)
        if value.shape != old.shape:
            raise ScenarioError(
                f"model field {name}: new value has shape {value.shape}, expected {old.shape}"
            )
        self._updates[name] = value

    @property
    def changed(self) -> set[str]:
        return set(self._updates)

    def updates(self) -> dict[str, Any]:
        return dict(self._updates)

    def model(self) -> Any:
        return self._model.tree_replace(self._updates) if self._updates else self._model


@dataclasses.dataclass(frozen=True)
class RobotIndex:
    """Ids of what the scenarios address, resolved from the model's names once.

    ``floor_geoms``: collision geoms of the world body (the floor plane or a terrain
    heightfield); ``robot_geoms``: collision geoms of the robot; ``feet``: foot geom id by leg
    name (``"left_leg1"``); ``motor_actuators``/``motor_dofs``: by side; ``policy_ctrl``: the
    actuator ids of ``task.POLICY_ACTUATORS`` (the control path's order).
    """

    base_body: int
    #: The base and its ancestors up to the world (whose subtree masses a payload changes).
    base_chain: tuple[int, ...]
    floor_geoms: tuple[int, ...]
    robot_geoms: tuple[int, ...]
    feet: dict[str, int]
    motor_actuators: dict[str, int]
    motor_dofs: dict[str, int]
    tail_actuator: int
    loop_sites: tuple[int, ...]
    terrain_geom: int | None
    #: The floor plane (``"floor"``); in a terrain variant it lies under the heightfield.
    floor_geom: int | None
    #: The model's friction cone is pyramidal (``Friction`` then rescales ``opt.impratio``).
    pyramidal: bool
    nbody: int
    ngeom: int

    @classmethod
    def of(cls, m: mujoco.MjModel) -> RobotIndex:
        def need(kind: mujoco.mjtObj, name: str, what: str) -> int:
            i = mujoco.mj_name2id(m, kind, name)
            if i < 0:
                raise ScenarioError(f"the model has no {what} named {name!r}")
            return int(i)

        base = need(mujoco.mjtObj.mjOBJ_BODY, BASE_BODY, "body")
        collide = (m.geom_contype != 0) | (m.geom_conaffinity != 0)
        world = m.geom_bodyid == 0
        floor = tuple(int(g) for g in np.nonzero(collide & world)[0])
        robot = tuple(int(g) for g in np.nonzero(collide & ~world)[0])
        if not floor:
            raise ScenarioError("the model has no floor: no collision geom on the world body")
        feet: dict[str, int] = {}
        for g in robot:
            match = _FOOT.match(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or "")
            if match:
                feet[f"{match.group(1)}_leg{match.group(2)}"] = g
        actuator = mujoco.mjtObj.mjOBJ_ACTUATOR
        actuators = {s: need(actuator, n, "actuator") for s, n in MOTORS.items()}
        dofs = {s: int(m.jnt_dofadr[m.actuator_trnid[a, 0]]) for s, a in actuators.items()}
        sites = []
        for e in range(m.neq):
            if int(m.eq_type[e]) == int(mujoco.mjtEq.mjEQ_CONNECT) and int(m.eq_objtype[e]) == int(
                mujoco.mjtObj.mjOBJ_SITE
            ):
                sites.append(int(m.eq_obj1id[e]))
        chain = [base]
        while chain[-1] != 0:
            chain.append(int(m.body_parentid[chain[-1]]))
        return cls(
            base_body=base,
            base_chain=tuple(chain),
            floor_geoms=floor,
            robot_geoms=robot,
            feet=dict(sorted(feet.items())),
            motor_actuators=actuators,
            motor_dofs=dofs,
            tail_actuator=need(mujoco.mjtObj.mjOBJ_ACTUATOR, TAIL_ACTUATOR, "actuator"),
            loop_sites=tuple(sites),
            terrain_geom=_optional_id(m, mujoco.mjtObj.mjOBJ_GEOM, TERRAIN_GEOM),
            floor_geom=_optional_id(m, mujoco.mjtObj.mjOBJ_GEOM, FLOOR_GEOM),
            pyramidal=int(m.opt.cone) == int(mujoco.mjtCone.mjCONE_PYRAMIDAL),
            nbody=int(m.nbody),
            ngeom=int(m.ngeom),
        )

    @property
    def contact_geoms(self) -> tuple[int, ...]:
        return self.floor_geoms + self.robot_geoms

    @property
    def crank_dofs(self) -> list[int]:
        """The crank joints' dof addresses, left then right: the order of the cranks' speeds in
        ``task.observation`` (``TaskConfig.uses_crank_speeds``)."""
        return [self.motor_dofs["left"], self.motor_dofs["right"]]

    def foot(self, leg: str) -> int:
        if leg not in self.feet:
            raise ScenarioError(f"no leg named {leg!r}; the robot's legs are {sorted(self.feet)}")
        return self.feet[leg]
