"""Per-env C MuJoCo models for a randomization drawn per episode (the ``mujoco`` backend).

The MJX backend rebuilds each env's model fields from the episode's uniforms at every step
(``scenarios.per_episode``). C MuJoCo steps a list of ``MjModel`` objects in one
``mujoco.rollout`` call, one per env, so the C backend keeps one model copy per env and
rebuilds it only when that env's uniforms change (a new episode, or a fresh start after an
invalid state): the copy's fields the last draw changed are first restored from the base
model, then the draw is applied with the same ``scenarios.edit_fields`` the JAX env runs, on
:class:`~scorpion_mjx.scenarios.fields.NumpyFields`. No field is written twice and draws
never accumulate (a payload's mass is added to the base mass, not to the last episode's).

A rebuild costs well under a millisecond of Python per env; with 500-step episodes it runs
for about one env in 500 per step, next to 15 physics substeps for every env.

Memory: the env passes a base compiled without the scene's render-only textures
(``scenarios.without_textures``), 0.1 MB a copy where the full scene is 5.1 MB; at the GPU
layout's 8,192 envs that is 0.9 GB instead of 42 GB (the full copies ran a 24 GB machine out
of memory, 2026-12-18).
"""

from __future__ import annotations

import copy
from collections.abc import Sequence

import mujoco
import numpy as np

from scorpion_mjx.scenarios.fields import NumpyFields, RobotIndex
from scorpion_mjx.scenarios.randomize import Uniform, edit_fields, total_size


class EpisodeModels:
    """One ``MjModel`` per env, holding that env's current draw of ``items``."""

    def __init__(self, base: mujoco.MjModel, items: Sequence[Uniform], robot: RobotIndex) -> None:
        self.base = base
        self.items = tuple(items)
        self.robot = robot
        self.size = total_size(self.items)
        self._models: list[mujoco.MjModel] = []
        self._u = np.empty((0, self.size))
        self._changed: list[set[str]] = []
        self.rebuilds = 0  # models rebuilt so far (for tests and benchmarks)

    def _grow(self, n: int) -> None:
        while len(self._models) < n:
            self._models.append(copy.deepcopy(self.base))
            self._changed.append(set())
        if self._u.shape[0] < n:
            pad = np.full((n - self._u.shape[0], self.size), np.nan)
            self._u = np.concatenate([self._u, pad])

    def _restore(self, i: int) -> None:
        base, model = NumpyFields(self.base), NumpyFields(self._models[i])
        for name in self._changed[i]:
            model.set(name, base.get(name))
        self._changed[i] = set()

    def rebuild(self, i: int, u: np.ndarray) -> mujoco.MjModel:
        """Env ``i``'s model set to the draw ``u`` (from the base model, not the last draw)."""
        self._grow(i + 1)
        self._restore(i)
        fields = NumpyFields(self._models[i])
        edit_fields(fields, self.items, np.asarray(u, dtype=np.float64), self.robot)
        self._changed[i] = set(fields.changed)
        self._u[i] = u
        self.rebuilds += 1
        return self._models[i]

    def models_for(self, u: np.ndarray) -> list[mujoco.MjModel]:
        """The models of a batch whose episodes drew ``u`` (B, size): env ``i`` gets model
        ``i``, rebuilt where its row of ``u`` differs from the draw it holds."""
        u = np.asarray(u, dtype=np.float64)
        if u.ndim != 2 or u.shape[1] != self.size:
            raise ValueError(f"expected uniforms of shape (batch, {self.size}), got {u.shape}")
        if not np.all(np.isfinite(u)):
            raise ValueError("the episode's uniforms are not finite")
        n = u.shape[0]
        self._grow(n)
        stale = np.nonzero(np.any(self._u[:n] != u, axis=1))[0]
        for i in stale:
            self.rebuild(int(i), u[i])
        return self._models[:n]
