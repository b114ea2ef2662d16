"""Uneven ground as a heightfield: rough terrain and a step field.

Geometry that changes which surfaces exist cannot be a batched field of a compiled model, so
terrain is a model variant: the scene with a heightfield geom (``terrain``) of its floor's
contact settings over its floor plane, compiled once (:func:`terrain_model`). A
heightfield, not a field of box geoms, because it is one geom: MJX and MuJoCo Warp collide
each foot with the few cells under it, where boxes would add a geom pair per foot and box.

The ground is carved below the nominal floor: its highest points are at z = 0, the rest down
to -``height``. The robot's start pose (made for the flat floor) thus never starts inside the
ground; it drops at most the terrain's height at the start. The heights in the heightfield
are normalised to [0, 1]; the depth scale is a model field per env in both engines
(``hfield_data`` scaled and the geom lowered), so :class:`Rough` and :class:`StepField` can
randomize their height below the height the variant was compiled with.

The heightfield is a patch (+-1.5 m, the arena and half a metre beyond); the floor plane
stays under it, ``FLOOR_BELOW_TERRAIN_M`` below its lowest point, so the world has no edge.
Without it, a robot that left the patch fell into the void: under random actions on a
low-friction slope, 4 of 300 five-second episodes slid off and fell 19-32 m (C MuJoCo,
2026-12-22). MuJoCo Warp's loop-gap events on rough ground (13 env steps >= 1 mm in
1,048,576 before, on one H100) were not all of that: 5 remained with the floor (one H200;
docs/physics_validity.md).
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Any, ClassVar

import mujoco
import numpy as np

from scorpion_mjx.scenarios.base import Scenario, ScenarioError, check_choice, check_range
from scorpion_mjx.scenarios.fields import FLOOR_GEOM, TERRAIN_GEOM, Fields, RobotIndex

TERRAIN_HFIELD = "terrain"
#: How far (m) the floor plane lies below the heightfield's lowest point: deep enough that a
#: foot pressed into the lowest cell never touches both (a duplicate, stiffer contact), small
#: against the terrain's heights.
FLOOR_BELOW_TERRAIN_M = 0.002
TERRAIN_KINDS: tuple[str, ...] = ("rough", "steps")


@dataclasses.dataclass(frozen=True)
class TerrainSpec:
    """A heightfield: ``kind`` "rough" (smooth random bumps of about ``feature_m`` across) or
    "steps" (square tiles ``feature_m`` wide, each at a random depth); depths down to
    ``height_m`` below z = 0; ``half_size_m`` half the side of the square it covers (the
    arena is +-1 m); ``cell_m`` its grid spacing; ``seed`` the random layout.

    2 cm cells: MJX collides a foot sphere (7 mm radius) with a 2 x 2 grid of cells (3 x 3
    with 1 cm cells: 2.25x the prism collisions), and C MuJoCo makes fewer contacts per foot
    (up to 7-11 per geom with 1 cm cells). The loop-gap events under random actions were about
    as rare either way (docs/physics_validity.md)."""

    kind: str
    height_m: float
    feature_m: float
    seed: int = 0
    half_size_m: float = 1.5
    cell_m: float = 0.02
    base_m: float = 0.05

    def __post_init__(self) -> None:
        check_choice("terrain", "kind", self.kind, TERRAIN_KINDS)
        check_range("terrain", "height_m", self.height_m, 1e-4, 0.2, "m")
        check_range("terrain", "feature_m", self.feature_m, 2 * self.cell_m, 2.0, "m")
        check_range("terrain", "half_size_m", self.half_size_m, 0.1, 10.0, "m")
        check_range("terrain", "cell_m", self.cell_m, 0.002, 0.1, "m")

    @property
    def n(self) -> int:
        """Grid points per side."""
        return int(round(2 * self.half_size_m / self.cell_m)) + 1

    def heights(self) -> np.ndarray:
        """(n, n) normalised heights in [0, 1] (1 = z 0, 0 = z -height), row = y, col = x."""
        rng = np.random.default_rng(self.seed)
        n = self.n
        coords = np.linspace(-self.half_size_m, self.half_size_m, n)
        if self.kind == "steps":
            tiles = int(np.ceil(2 * self.half_size_m / self.feature_m)) + 1
            depth = rng.uniform(0.0, 1.0, size=(tiles, tiles))
            idx = np.floor((coords + self.half_size_m) / self.feature_m).astype(int)
            h = depth[np.ix_(idx, idx)]
        else:
            # White noise low-passed with a Gaussian of sigma = feature / 4 (FFT, periodic).
            noise = rng.standard_normal((n, n))
            k = np.fft.fftfreq(n, d=self.cell_m)
            kx, ky = np.meshgrid(k, k, indexing="ij")
            sigma = self.feature_m / 4.0
            filt = np.exp(-2.0 * (np.pi * sigma) ** 2 * (kx**2 + ky**2))
            h = np.real(np.fft.ifft2(np.fft.fft2(noise) * filt))
        h = h - h.min()
        top = h.max()
        return h / top if top > 0 else np.ones_like(h)

    def add_to(self, spec: mujoco.MjSpec) -> None:
        """Add the heightfield (the floor's contact settings) and lower the floor plane to
        ``FLOOR_BELOW_TERRAIN_M`` under its lowest point (module docstring)."""
        floor = spec.geom(FLOOR_GEOM)
        if floor is None:
            raise ScenarioError(f"terrain: the scene has no geom named {FLOOR_GEOM!r}")
        if floor.type != mujoco.mjtGeom.mjGEOM_PLANE or np.any(np.asarray(floor.pos) != 0.0):
            raise ScenarioError(
                f"terrain: the scene's {FLOOR_GEOM!r} should be a plane at the origin"
            )
        hfield = spec.add_hfield()
        hfield.name = TERRAIN_HFIELD
        hfield.nrow = self.n
        hfield.ncol = self.n
        hfield.size = [self.half_size_m, self.half_size_m, self.height_m, self.base_m]
        hfield.userdata = self.heights().ravel().tolist()
        geom = spec.worldbody.add_geom()
        geom.name = TERRAIN_GEOM
        geom.type = mujoco.mjtGeom.mjGEOM_HFIELD
        geom.hfieldname = TERRAIN_HFIELD
        geom.pos = [0.0, 0.0, -self.height_m]
        for attr in ("friction", "contype", "conaffinity", "condim", "solref", "solimp"):
            setattr(geom, attr, getattr(floor, attr))
        geom.material = floor.material
        floor.pos = [0.0, 0.0, floor_z(self.height_m)]


def without_textures(spec: mujoco.MjSpec) -> mujoco.MjSpec:
    """``spec`` with its textures deleted and its materials' texture slots emptied.

    Textures are render-only (no physics or collision field reads them), yet the committed
    skybox alone is 4.7 MB of the scene's 5.1 MB model: whoever keeps one ``MjModel`` per env
    compiles without them (``envs.episode_models`` has the figures)."""
    for tex in list(spec.textures):
        spec.delete(tex)
    for mat in spec.materials:
        mat.textures = [""] * len(mat.textures)
    return spec


def terrain_model(
    model_path: str | os.PathLike, terrain: TerrainSpec | None, textures: bool = True
) -> mujoco.MjModel:
    """The scene at ``model_path`` with ``terrain`` over its floor (None: the scene's own
    floor), compiled; ``textures=False`` leaves out the render-only textures
    (:func:`without_textures`)."""
    path = Path(model_path)
    spec = mujoco.MjSpec.from_file(str(path))
    if terrain is not None:
        terrain.add_to(spec)
    if not textures:
        without_textures(spec)
    return spec.compile()


def floor_z(height_m: Any) -> Any:
    """Height (m) of the floor plane under a terrain ``height_m`` deep (module docstring)."""
    return -height_m - FLOOR_BELOW_TERRAIN_M


class _TerrainScenario(Scenario):
    """Common part of the heightfield scenarios: the variant, and its height per env."""

    kind: ClassVar[str] = "rough"
    height_cm: float
    feature_cm: float
    seed: int
    #: Height (cm) the variant is compiled with; None = ``height_cm``. Domain randomization
    #: compiles at the top of its range and scales each env's terrain down to its draw.
    build_height_cm: float | None

    def _check(self, low_cm: float, high_cm: float) -> None:
        check_range(self.name, "height_cm", self.height_cm, low_cm, high_cm, "cm")
        check_range(self.name, "feature_cm", self.feature_cm, 4.0, 200.0, "cm")
        if self.build_height_cm is not None:
            check_range(self.name, "build_height_cm", self.build_height_cm, 0.01, high_cm, "cm")

    def terrain(self) -> TerrainSpec:
        build = self.build_height_cm if self.build_height_cm is not None else self.height_cm
        return TerrainSpec(
            kind=self.kind,
            height_m=float(build) / 100.0,
            feature_m=float(self.feature_cm) / 100.0,
            seed=int(self.seed),
        )

    def edit_model(self, fields: Fields, robot: RobotIndex) -> None:
        if self.build_height_cm is None:
            return  # compiled at this height: nothing to scale
        xp = fields.xp
        if robot.terrain_geom is None:
            raise ScenarioError(f"{self.name}: the model has no terrain geom {TERRAIN_GEOM!r}")
        scale = xp.asarray(self.height_cm, dtype=float) / float(self.build_height_cm)
        height_m = scale * self.build_height_cm / 100.0
        fields.set("hfield_data", fields.get("hfield_data") * scale)
        fields.at_set("geom_pos", (robot.terrain_geom, 2), -height_m)
        if robot.floor_geom is not None:
            fields.at_set("geom_pos", (robot.floor_geom, 2), floor_z(height_m))


@dataclasses.dataclass(frozen=True)
class Rough(_TerrainScenario):
    """Rough ground: smooth random bumps and hollows ``height_cm`` deep (cm, top to bottom)
    about ``feature_cm`` across, from seed ``seed``; a heightfield of 2 cm cells over +-1.5 m.
    Range 0.01-10 cm.
    """

    name: ClassVar[str] = "rough"
    summary: ClassVar[str] = "random bumps and hollows (heightfield)"
    kind: ClassVar[str] = "rough"

    height_cm: float = 2.0
    feature_cm: float = 10.0
    seed: int = 0
    build_height_cm: float | None = None

    def __post_init__(self) -> None:
        self._check(0.01, 10.0)


@dataclasses.dataclass(frozen=True)
class StepField(_TerrainScenario):
    """A field of square tiles ``feature_cm`` wide, each at a random depth of up to
    ``height_cm`` (cm): steps up and down between neighbouring tiles (the heightfield's 2 cm
    cells make each step edge a 2 cm wide ramp). Range 0.01-10 cm.
    """

    name: ClassVar[str] = "steps"
    summary: ClassVar[str] = "tiles at random depths: steps up and down (heightfield)"
    kind: ClassVar[str] = "steps"

    height_cm: float = 1.5
    feature_cm: float = 20.0
    seed: int = 0
    build_height_cm: float | None = None

    def __post_init__(self) -> None:
        self._check(0.01, 10.0)


def terrain_geom_id(m: mujoco.MjModel) -> int | None:
    i = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, TERRAIN_GEOM)
    return int(i) if i >= 0 else None


def hfield_heights(m: mujoco.MjModel) -> Any:
    """The terrain's normalised heights as the model holds them (tests / plots)."""
    i = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_HFIELD, TERRAIN_HFIELD)
    if i < 0:
        raise ScenarioError("the model has no terrain heightfield")
    adr, nr, nc = int(m.hfield_adr[i]), int(m.hfield_nrow[i]), int(m.hfield_ncol[i])
    return np.asarray(m.hfield_data[adr : adr + nr * nc]).reshape(nr, nc)
