"""C MuJoCo physics backend: a whole batch stepped in one ``jax.pure_callback``.

On CPUs C MuJoCo is 30-100x faster than MJX. The JAX-side physics state of an env is its
full physics state vector (``mujoco.mjtState.mjSTATE_FULLPHYSICS``: time, qpos, qvel, act,
...) in a :class:`CState`; ``qpos``/``qvel``/``time`` are views sliced out of it. One control
step sends the states and controls of every env to the host in a single callback
(``vmap_method="broadcast_all"``, so ``jax.vmap`` over envs batches the call instead of
looping), which runs ``mujoco.rollout`` over all envs on a persistent thread pool with one
``MjData`` per thread (created once) and the control repeated for the substeps.

Notes:
- ``mujoco.rollout`` zeroes ``qacc_warmstart`` at the start of every call, so the first
  substep of a control step starts the constraint solver cold. This makes the result
  independent of which thread ran an env before (deterministic), and differs from an
  ``mj_step`` loop that keeps the warmstart only by the solver tolerance.
- ``mujoco.rollout`` stops advancing an env once MuJoCo raises a warning; with auto-reset
  disabled (the env does that) a diverging state shows up as NaN and ends the episode.
- The state is kept in JAX's default float dtype (float32 unless x64 is enabled); the
  callback computes in float64. Enable x64 globally (``jax.config.update("jax_enable_x64",
  True)``): under the ``jax.enable_x64()`` context manager alone (JAX 0.10) the callback's
  thread does not see the setting, JAX casts its float64 result to float32, and the step
  fails with "Incorrect output dtype".
- A randomization drawn per episode (``episode_models``, ``envs.episode_models``) gives every
  env its own ``MjModel``: ``step(..., episode_u=u)`` sends the episode's uniforms with the
  state, and the host rolls each env out on the model of its draw (rebuilt when it changes).
"""

from __future__ import annotations

import dataclasses
import os
import threading
from typing import Any

import jax
import jax.numpy as jnp
import mujoco
import mujoco.rollout
import numpy as np
from flax import struct

from scorpion_mjx.envs.episode_models import EpisodeModels

FULLPHYSICS = int(mujoco.mjtState.mjSTATE_FULLPHYSICS)


@dataclasses.dataclass(frozen=True)
class StateLayout:
    """Offsets of the elements of an ``mjSTATE_FULLPHYSICS`` vector."""

    size: int
    time: int
    qpos: slice
    qvel: slice

    @classmethod
    def of(cls, m: mujoco.MjModel) -> StateLayout:
        offsets: dict[int, tuple[int, int]] = {}
        off = 0
        bit = 1
        while bit <= FULLPHYSICS:
            if FULLPHYSICS & bit:
                n = int(mujoco.mj_stateSize(m, bit))
                offsets[bit] = (off, n)
                off += n
            bit <<= 1
        if off != int(mujoco.mj_stateSize(m, FULLPHYSICS)):
            raise RuntimeError("mjSTATE_FULLPHYSICS layout does not add up")
        t0, _ = offsets[int(mujoco.mjtState.mjSTATE_TIME)]
        q0, nq = offsets[int(mujoco.mjtState.mjSTATE_QPOS)]
        v0, nv = offsets[int(mujoco.mjtState.mjSTATE_QVEL)]
        layout = cls(size=off, time=t0, qpos=slice(q0, q0 + nq), qvel=slice(v0, v0 + nv))
        layout._check(m)
        return layout

    def _check(self, m: mujoco.MjModel) -> None:
        d = mujoco.MjData(m)
        d.time = 1.25
        d.qpos[:] = np.arange(m.nq) + 10.0
        d.qvel[:] = np.arange(m.nv) + 1000.0
        s = np.empty(self.size)
        mujoco.mj_getState(m, d, s, FULLPHYSICS)
        ok = (
            s[self.time] == d.time
            and np.array_equal(s[self.qpos], d.qpos)
            and np.array_equal(s[self.qvel], d.qvel)
        )
        if not ok:
            raise RuntimeError("unexpected mjSTATE_FULLPHYSICS layout")

    def __hash__(self) -> int:  # slices are unhashable before Python 3.12
        return hash((self.size, self.time, self.qpos.start, self.qpos.stop, self.qvel.start))


@struct.dataclass
class CState:
    """Physics state of one env (or a batch) for the C MuJoCo backend."""

    #: (..., nstate) ``mjSTATE_FULLPHYSICS`` vector.
    physics: jax.Array
    #: (..., nu) the controls applied in the last control step.
    ctrl: jax.Array
    layout: StateLayout = struct.field(pytree_node=False)

    @property
    def qpos(self) -> jax.Array:
        return self.physics[..., self.layout.qpos]

    @property
    def qvel(self) -> jax.Array:
        return self.physics[..., self.layout.qvel]

    @property
    def time(self) -> jax.Array:
        return self.physics[..., self.layout.time]


class MujocoPhysics:
    """C MuJoCo stepped through ``mujoco.rollout`` inside one ``jax.pure_callback``."""

    name = "mujoco"

    def __init__(
        self,
        mj_model: mujoco.MjModel,
        substeps: int,
        nthread: int | None = None,
        template: mujoco.MjData | None = None,
        episode_models: EpisodeModels | None = None,
    ) -> None:
        if substeps < 1:
            raise ValueError(f"substeps must be >= 1, got {substeps}")
        self.mj_model = mj_model
        self.episode_models = episode_models
        if episode_models is not None:
            # The rollout skips MuJoCo's checks; the per-env models (built from their own,
            # texture-free base) must have this model's sizes to share its MjData.
            sizes = ("nq", "nv", "nu", "na", "nbody", "ngeom", "neq", "nsite", "nsensordata")
            diff = [n for n in sizes if getattr(episode_models.base, n) != getattr(mj_model, n)]
            if diff:
                raise ValueError(
                    f"episode_models' base model differs from the batch model in {diff}"
                )
        self.substeps = int(substeps)
        self.nthread = int(nthread or os.cpu_count() or 1)
        self.layout = StateLayout.of(mj_model)
        # One MjData per worker thread, made once; the pool persists with this object.
        self._datas = [mujoco.MjData(mj_model) for _ in range(self.nthread)]
        self._rollout = mujoco.rollout.Rollout(nthread=self.nthread if self.nthread > 1 else 0)
        self._lock = threading.Lock()  # pmap may call the callback from several threads
        self._buffers: dict[int, tuple[list[mujoco.MjModel], np.ndarray, np.ndarray]] = {}
        if template is None:
            template = mujoco.MjData(mj_model)
            mujoco.mj_forward(mj_model, template)
        s = np.empty(self.layout.size)
        mujoco.mj_getState(mj_model, template, s, FULLPHYSICS)
        s[self.layout.time] = 0.0
        self._template = s
        self.calls = 0  # host callbacks made (for tests / benchmarks)

    # ------------------------------------------------------------------ JAX side
    def init(
        self, qpos: jax.Array, qvel: jax.Array, ctrl: jax.Array, forward: bool = True
    ) -> CState:
        """The physics state at (qpos, qvel); ``forward`` is accepted for parity (unused)."""
        del forward
        dtype = jnp.zeros(()).dtype  # JAX's default float
        phys = jnp.asarray(self._template, dtype)
        phys = phys.at[self.layout.qpos].set(jnp.asarray(qpos, dtype))
        phys = phys.at[self.layout.qvel].set(jnp.asarray(qvel, dtype))
        return CState(physics=phys, ctrl=jnp.asarray(ctrl, dtype), layout=self.layout)

    def step(self, s: CState, ctrl: jax.Array, episode_u: jax.Array | None = None) -> CState:
        """One control step; ``episode_u``: the episode's uniforms, with ``episode_models``."""
        ctrl = jnp.asarray(ctrl, s.physics.dtype)
        out = jax.ShapeDtypeStruct(s.physics.shape, s.physics.dtype)
        if (episode_u is None) != (self.episode_models is None):
            raise ValueError(
                "episode_u and episode_models go together: a per-episode randomization of "
                "model fields needs both, a nominal batch neither"
            )
        extra = () if episode_u is None else (jnp.asarray(episode_u, s.physics.dtype),)
        phys = jax.pure_callback(
            self._host_step, out, s.physics, ctrl, *extra, vmap_method="broadcast_all"
        )
        return s.replace(physics=phys, ctrl=jnp.broadcast_to(ctrl, s.ctrl.shape))

    @staticmethod
    def where(done: jax.Array, fresh: CState, current: CState) -> CState:
        """``fresh`` where ``done`` else ``current`` (inside vmap: per env)."""
        return jax.tree_util.tree_map(lambda f, x: jnp.where(done, f, x), fresh, current)

    @staticmethod
    def qpos(s: CState) -> jax.Array:
        return s.qpos

    @staticmethod
    def qvel(s: CState) -> jax.Array:
        return s.qvel

    def replace(self, s: CState, qpos: Any = None, qvel: Any = None) -> CState:
        """The same state with qpos and/or qvel overwritten (for tests and tools)."""
        phys = s.physics
        if qpos is not None:
            phys = phys.at[..., self.layout.qpos].set(jnp.asarray(qpos, phys.dtype))
        if qvel is not None:
            phys = phys.at[..., self.layout.qvel].set(jnp.asarray(qvel, phys.dtype))
        return s.replace(physics=phys)

    # ----------------------------------------------------------------- host side
    def _buffers_for(self, nbatch: int) -> tuple[list[mujoco.MjModel], np.ndarray, np.ndarray]:
        buf = self._buffers.get(nbatch)
        if buf is None:
            models = [self.mj_model] * nbatch
            control = np.empty((nbatch, self.substeps, self.mj_model.nu))
            states = np.empty((nbatch, self.substeps, self.layout.size))
            buf = self._buffers[nbatch] = (models, control, states)
        return buf

    def rollout(
        self, physics: np.ndarray, ctrl: np.ndarray, episode_u: np.ndarray | None = None
    ) -> np.ndarray:
        """Host: step states (B, nstate) with controls (B, nu) held for ``substeps``; with
        ``episode_u`` (B, k) each env on the model of its episode's draw."""
        physics = np.asarray(physics, dtype=np.float64)
        nbatch = physics.shape[0]
        if nbatch == 0:
            return physics.copy()
        with self._lock:
            models, control, states = self._buffers_for(nbatch)
            if episode_u is not None:
                if self.episode_models is None:
                    raise ValueError("episode_u given, but this physics has no episode_models")
                models = self.episode_models.models_for(episode_u)
            control[:] = np.asarray(ctrl, dtype=np.float64)[:, None, :]
            self._rollout.rollout(
                models,
                self._datas,
                np.ascontiguousarray(physics),
                control,
                nstep=self.substeps,
                state=states,
                skip_checks=True,
            )
            self.calls += 1
            return states[:, -1].copy()

    def _host_step(self, physics: Any, ctrl: Any, episode_u: Any = None) -> np.ndarray:
        physics = np.asarray(physics)
        ctrl = np.asarray(ctrl)
        batch = physics.shape[:-1]
        flat = physics.reshape(-1, self.layout.size)
        u = None if episode_u is None else np.asarray(episode_u).reshape(flat.shape[0], -1)
        out = self.rollout(flat, ctrl.reshape(-1, self.mj_model.nu), u)
        return out.reshape(batch + (self.layout.size,)).astype(physics.dtype)

    def close(self) -> None:
        self._rollout.close()
