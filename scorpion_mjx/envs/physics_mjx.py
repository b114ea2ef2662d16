"""MJX physics backend: ``mujoco.mjx`` data stepped in pure JAX.

The physics state is an ``mjx.Data`` (it has ``qpos``, ``qvel``, ``ctrl``, ``time`` like
``mujoco.MjData``). One control step is ``substeps`` calls of ``mjx.step`` in a ``lax.scan``
with the control held; batching is left to ``jax.vmap`` (Brax's ``VmapWrapper``).
"""

from __future__ import annotations

import copy
import warnings
from typing import Any

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from mujoco import mjx

#: Most contacts MuJoCo Warp's collision functions write for one geom pair, by (sorted) type
#: pair: a sphere or ellipsoid on a plane touches once, a capsule twice, a box's eight corners
#: are each tested (Warp writes every corner within the margin, C MuJoCo at most four).
_G = mujoco.mjtGeom
_PAIR_CONTACTS: dict[tuple[int, int], int] = {
    tuple(sorted((int(a), int(b)))): n
    for a, b, n in (
        (_G.mjGEOM_PLANE, _G.mjGEOM_SPHERE, 1),
        (_G.mjGEOM_PLANE, _G.mjGEOM_ELLIPSOID, 1),
        (_G.mjGEOM_PLANE, _G.mjGEOM_CAPSULE, 2),
        (_G.mjGEOM_PLANE, _G.mjGEOM_BOX, 8),
        (_G.mjGEOM_SPHERE, _G.mjGEOM_SPHERE, 1),
        (_G.mjGEOM_SPHERE, _G.mjGEOM_CAPSULE, 1),
        (_G.mjGEOM_SPHERE, _G.mjGEOM_BOX, 1),
        (_G.mjGEOM_CAPSULE, _G.mjGEOM_CAPSULE, 2),
    )
}
#: The pairs above go through MuJoCo Warp's primitive narrowphase; every other type pair
#: through its convex (GJK / EPA) or heightfield path, which takes a CCD scratch row per pair.
_PRIMITIVE_PAIRS = frozenset(_PAIR_CONTACTS)
#: A heightfield pair: MuJoCo Warp's heightfield kernel writes at most 4 contacts for a geom
#: (the deepest, then three spread over the prisms it found in contact;
#: ``collision_convex.ccd_hfield_kernel``, mujoco-mjx 4.2.0), not mjMAXCONPAIR.
_HFIELD_PAIR_CONTACTS = 4
_PAIR_CONTACTS.update(
    {
        tuple(sorted((int(_G.mjGEOM_HFIELD), int(t)))): _HFIELD_PAIR_CONTACTS
        for t in (
            _G.mjGEOM_SPHERE,
            _G.mjGEOM_CAPSULE,
            _G.mjGEOM_ELLIPSOID,
            _G.mjGEOM_CYLINDER,
            _G.mjGEOM_BOX,
            _G.mjGEOM_MESH,
        )
    }
)
#: Any other type pair (meshes, cylinders, box-box ...): C MuJoCo's per-pair cap, mjMAXCONPAIR.
_OTHER_PAIR_CONTACTS = 50


def _colliding_pairs(m: mujoco.MjModel) -> list[tuple[int, int]]:
    """Every geom pair the contype/conaffinity bits let collide, and every explicit ``<pair>``."""
    contype, conaff = m.geom_contype.astype(np.int64), m.geom_conaffinity.astype(np.int64)
    can = (contype[:, None] & conaff[None, :]) | (conaff[:, None] & contype[None, :])
    same_body = m.geom_bodyid[:, None] == m.geom_bodyid[None, :]
    i, j = np.nonzero(np.triu((can != 0) & ~same_body, k=1))
    pairs = list(zip(i.tolist(), j.tolist(), strict=True))
    pairs += [(int(a), int(b)) for a, b in zip(m.pair_geom1, m.pair_geom2, strict=True)]
    return pairs


def _type_pair(m: mujoco.MjModel, a: int, b: int) -> tuple[int, int]:
    return tuple(sorted((int(m.geom_type[a]), int(m.geom_type[b]))))


def warp_ccd_rows(m: mujoco.MjModel) -> int | None:
    """CCD scratch rows one world can need in MuJoCo Warp, where the model has a heightfield;
    None without one (Warp then bounds that scratch itself).

    With a heightfield, Warp sizes its GJK / EPA scratch by ``naccdmax`` (default: naconmax)
    at ~5 kB a row: on rough ground, 1,024 envs' scratch was 3.3 GB, 4,096 envs' 13 GB, and
    both failed to allocate on one H100 (2026-12-22). A pair outside the primitive
    narrowphase takes at most one row per step, so the pairs are the bound.
    """
    if not m.nhfield:
        return None
    rows = sum(1 for a, b in _colliding_pairs(m) if _type_pair(m, a, b) not in _PRIMITIVE_PAIRS)
    return max(rows, 1)


def warp_buffer_sizes(
    m: mujoco.MjModel, worlds: int, naconmax: int | None = None, njmax: int | None = None
) -> dict[str, int]:
    """``mjx.make_data`` sizes for ``worlds`` worlds of ``m`` on MuJoCo Warp: contacts for the
    batch, constraint rows per world (:func:`warp_capacities`), CCD rows for the batch where
    the model has a heightfield (:func:`warp_ccd_rows`)."""
    ncon, rows = warp_capacities(m)
    sizes = {"naconmax": naconmax or ncon * worlds, "njmax": njmax or rows}
    ccd = warp_ccd_rows(m)
    if ccd is not None:
        sizes["naccdmax"] = ccd * worlds
    return sizes


def warp_capacities(m: mujoco.MjModel) -> tuple[int, int]:
    """(contacts, constraint rows) one world can need at most, for MuJoCo Warp's fixed buffers.

    Contacts: over every geom pair the contype/conaffinity bits let collide (and every explicit
    ``<pair>``), the most contacts Warp writes for that pair's types (``_PAIR_CONTACTS``).
    The scorpion: eleven spheres and one box on the floor, 11 x 1 + 8 = 19; on rough ground
    the same twelve on the heightfield too, 12 x 4 more (50 each before 2026-12-22: 619 per
    world, which sized Warp's CCD scratch past an H100 at 1,024 envs). An upper bound,
    not a guess: Warp skips contacts beyond its buffer (with a warning), which would change
    the physics; the same buffer holds the broadphase's candidate pairs, at least one slot
    each. Rows: 3 per ``connect``, 6 per other equality, per contact 2 (condim - 1) for
    pyramidal cones (condim for elliptic; 1 for condim 1), 1 per limited joint, 1 per dof
    with friction loss. Fewer slots are less memory and fewer idle GPU threads per kernel.
    """
    ncon = sum(
        _PAIR_CONTACTS.get(_type_pair(m, a, b), _OTHER_PAIR_CONTACTS)
        for a, b in _colliding_pairs(m)
    )
    ncon = max(ncon, 1)
    condim = int(max(m.geom_condim.max(initial=1), m.pair_dim.max(initial=1)))
    if condim == 1:
        per_contact = 1
    elif m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC:
        per_contact = condim
    else:
        per_contact = 2 * (condim - 1)
    nconnect = int(np.sum(m.eq_type == mujoco.mjtEq.mjEQ_CONNECT))
    rows = (
        3 * nconnect
        + 6 * (int(m.neq) - nconnect)
        + per_contact * ncon
        + int(np.sum(m.jnt_limited))
        + int(np.sum(m.dof_frictionloss > 0))
    )
    return ncon, rows


def _quiet_iteration_limit(model: mjx.Model) -> mjx.Model:
    """Keep MuJoCo Warp's overflow warnings (contact and constraint buffers) except the
    solver's and line search's iteration limits: the model's few Newton and line-search
    iterations are a deliberate budget (the acceptance figures hold with it), hit on most
    steps, and a warning printed every step would flood the log."""
    opt_impl = model.opt._impl
    quiet = int(opt_impl.warn_overflow) & ~warp_iteration_budget_bits()
    return model.replace(opt=model.opt.replace(_impl=opt_impl.replace(warn_overflow=quiet)))


def warp_iteration_budget_bits() -> int:
    """MuJoCo Warp's ``warn_overflow`` bits of the solver and line-search iteration limits."""
    from mujoco.mjx.third_party.mujoco_warp._src.types import OverflowType

    return int(OverflowType.ITERATIONS) | int(OverflowType.LS_ITERATIONS)


def warp_ready_model(mj_model: mujoco.MjModel) -> mujoco.MjModel:
    """A copy of ``mj_model`` MuJoCo Warp accepts: Warp never auto-resets (a diverged world
    stays NaN, as the env wants), and refuses a model that asks for it not to."""
    mj_model = copy.copy(mj_model)
    mj_model.opt.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_AUTORESET)
    return mj_model


class MjxPhysics:
    """Pure-JAX physics for one env (vmap it for a batch).

    ``impl="warp"`` runs MuJoCo Warp kernels through MJX (CUDA GPUs): its data has fixed
    contact and constraint buffers, ``naconmax`` contacts for the whole batch and ``njmax``
    rows per world (defaults: :func:`warp_capacities`, contacts times ``worlds``); the sizes
    used are in ``warp_sizes``. ``fusion`` > 1 (Warp only) runs that many physics steps per
    MJX call (:mod:`scorpion_mjx.envs.warp_substeps`); None = all ``substeps`` per call on
    Warp (1 where the binding cannot be fused, with a warning), 1 on JAX; the value used is
    ``self.fusion``. ``unroll`` unrolls the substep scan.
    Neither changes what is simulated (tests compare them with the plain loop).
    """

    name = "mjx"

    def __init__(
        self,
        mj_model: mujoco.MjModel,
        substeps: int,
        impl: str = "jax",
        naconmax: int | None = None,
        njmax: int | None = None,
        worlds: int = 1,
        unroll: int = 1,
        fusion: int | None = None,
    ) -> None:
        if substeps < 1:
            raise ValueError(f"substeps must be >= 1, got {substeps}")
        if unroll < 1:
            raise ValueError(f"unroll must be >= 1, got {unroll}")
        defaulted = fusion is None
        if fusion is None:
            fusion = int(substeps) if impl == "warp" else 1
        if fusion < 1 or substeps % fusion:
            raise ValueError(
                f"substep fusion {fusion} must be >= 1 and divide the {substeps} physics substeps "
                "of a control step (EnvConfig.substep_fusion)"
            )
        if fusion > 1 and impl != "warp":
            raise ValueError(f"fusion={fusion} needs impl='warp', got {impl!r}")
        self._step_fn: Any = mjx.step
        if fusion > 1:
            from scorpion_mjx.envs.warp_substeps import fused_step

            try:
                self._step_fn = fused_step(int(fusion))
            except RuntimeError as err:
                if not defaulted:
                    raise
                warnings.warn(
                    f"{err}; falling back to one MJX call per physics substep", stacklevel=2
                )
                fusion = 1
        self.mj_model = mj_model
        self.substeps = int(substeps)
        self.fusion = int(fusion)
        self.unroll = min(int(unroll), self.substeps // self.fusion)
        self.impl = impl
        self.warp_worlds = int(worlds)
        self.warp_sizes: dict[str, int] | None = None
        if impl == "warp":
            mj_model = warp_ready_model(mj_model)
        self.model = mjx.put_model(mj_model, impl=impl)
        if impl == "warp":
            self.model = _quiet_iteration_limit(self.model)
            self.warp_sizes = warp_buffer_sizes(mj_model, worlds, naconmax, njmax)
            self._data0 = mjx.make_data(mj_model, impl="warp", **self.warp_sizes)
        else:
            self._data0 = mjx.make_data(self.model, impl=impl)

    def init(
        self, qpos: jax.Array, qvel: jax.Array, ctrl: jax.Array, forward: bool = True
    ) -> mjx.Data:
        """A physics state at (qpos, qvel) with ``ctrl`` applied.

        With ``forward`` the derived quantities (kinematics, contacts, ...) are computed;
        without, they are the (finite) ones of the model's default data. ``mjx.step`` starts
        with a forward pass, so stepping either gives the same result.
        """
        d = self._data0.replace(
            qpos=jnp.asarray(qpos, self._data0.qpos.dtype),
            qvel=jnp.asarray(qvel, self._data0.qvel.dtype),
            ctrl=jnp.asarray(ctrl, self._data0.ctrl.dtype),
        )
        return mjx.forward(self.model, d) if forward else d

    def step(
        self, d: mjx.Data, ctrl: jax.Array, model_updates: dict[str, Any] | None = None
    ) -> mjx.Data:
        """``substeps`` physics steps with ``ctrl`` held; ``model_updates`` (field name ->
        value, e.g. a scenario's per-episode gravity) replace fields of the model first."""
        d = d.replace(ctrl=jnp.asarray(ctrl, d.ctrl.dtype))

        step_fn = self._step_fn
        model = self.model.tree_replace(model_updates) if model_updates else self.model

        def body(carry: Any, _: Any) -> tuple[Any, None]:
            return step_fn(model, carry), None

        d, _ = jax.lax.scan(body, d, None, length=self.substeps // self.fusion, unroll=self.unroll)
        return d

    @staticmethod
    def where(done: jax.Array, fresh: mjx.Data, current: mjx.Data) -> mjx.Data:
        """``fresh`` where ``done`` else ``current`` (inside vmap: per env). ``Data.where``
        leaves MuJoCo Warp's shared contact/constraint buffers alone."""
        return current.where(done, fresh)

    @staticmethod
    def qpos(d: mjx.Data) -> jax.Array:
        return d.qpos

    @staticmethod
    def qvel(d: mjx.Data) -> jax.Array:
        return d.qvel

    @staticmethod
    def replace(d: mjx.Data, qpos: jax.Array | None = None, qvel: jax.Array | None = None):
        """The same state with qpos and/or qvel overwritten (for tests and tools)."""
        if qpos is not None:
            d = d.replace(qpos=jnp.asarray(qpos, d.qpos.dtype))
        if qvel is not None:
            d = d.replace(qvel=jnp.asarray(qvel, d.qvel.dtype))
        return d
