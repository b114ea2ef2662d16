"""What MJX's two implementations would not simulate, or would simulate slowly, in a model:
read from the compiled ``mujoco.MjModel`` without importing JAX or Warp, so a converted robot
can be checked before anyone batches it.

The rules are those of mujoco-mjx 4.1 (MJX's "Feature Parity" and "Sharp Bits" documentation
and its source): MJX-JAX (``impl="jax"``) has no collision function for some geom pairs
(``mjx.put_model`` raises ``NotImplementedError`` on the first one), no margin on mesh pairs,
and runs convex-mesh collisions (a separating-axis test) slowly past about 200 hull vertices
against a primitive or 32 against another mesh; MuJoCo Warp (``impl="warp"``) collides every
rigid pair but not the ``implicit`` integrator; neither has the PGS solver.
``tests/test_urdf2mjcf_mjx.py`` checks the pair table against the installed MJX.
"""

from __future__ import annotations

import itertools
from collections import defaultdict
from dataclasses import dataclass

import mujoco

G = mujoco.mjtGeom
MESH, BOX = int(G.mjGEOM_MESH), int(G.mjGEOM_BOX)
#: Type pairs MuJoCo never collides (plane-plane, plane-hfield).
NO_PAIR = ((int(G.mjGEOM_PLANE),) * 2, (int(G.mjGEOM_PLANE), int(G.mjGEOM_HFIELD)))
#: Geom type pairs (lower type first) MJX-JAX has a collision function for
#: (``mujoco.mjx._src.collision_driver._COLLISION_FUNC``, mujoco-mjx 4.1).
JAX_PAIRS = frozenset(
    (int(a), int(b))
    for a, b in (
        (G.mjGEOM_PLANE, G.mjGEOM_SPHERE),
        (G.mjGEOM_PLANE, G.mjGEOM_CAPSULE),
        (G.mjGEOM_PLANE, G.mjGEOM_BOX),
        (G.mjGEOM_PLANE, G.mjGEOM_ELLIPSOID),
        (G.mjGEOM_PLANE, G.mjGEOM_CYLINDER),
        (G.mjGEOM_PLANE, G.mjGEOM_MESH),
        (G.mjGEOM_HFIELD, G.mjGEOM_SPHERE),
        (G.mjGEOM_HFIELD, G.mjGEOM_CAPSULE),
        (G.mjGEOM_HFIELD, G.mjGEOM_BOX),
        (G.mjGEOM_HFIELD, G.mjGEOM_MESH),
        (G.mjGEOM_SPHERE, G.mjGEOM_SPHERE),
        (G.mjGEOM_SPHERE, G.mjGEOM_CAPSULE),
        (G.mjGEOM_SPHERE, G.mjGEOM_CYLINDER),
        (G.mjGEOM_SPHERE, G.mjGEOM_ELLIPSOID),
        (G.mjGEOM_SPHERE, G.mjGEOM_BOX),
        (G.mjGEOM_SPHERE, G.mjGEOM_MESH),
        (G.mjGEOM_CAPSULE, G.mjGEOM_CAPSULE),
        (G.mjGEOM_CAPSULE, G.mjGEOM_BOX),
        (G.mjGEOM_CAPSULE, G.mjGEOM_ELLIPSOID),
        (G.mjGEOM_CAPSULE, G.mjGEOM_CYLINDER),
        (G.mjGEOM_CAPSULE, G.mjGEOM_MESH),
        (G.mjGEOM_ELLIPSOID, G.mjGEOM_ELLIPSOID),
        (G.mjGEOM_ELLIPSOID, G.mjGEOM_CYLINDER),
        (G.mjGEOM_CYLINDER, G.mjGEOM_CYLINDER),
        (G.mjGEOM_BOX, G.mjGEOM_BOX),
        (G.mjGEOM_BOX, G.mjGEOM_MESH),
        (G.mjGEOM_MESH, G.mjGEOM_MESH),
    )
)
#: MJX-JAX's guidance (Sharp Bits, "Collisions between large meshes"): convex hulls of about
#: 200 vertices or fewer against primitives, fewer than 32 against another mesh (or a box,
#: which MJX-JAX collides as a mesh).
MESH_PRIMITIVE_VERTS = 200
MESH_MESH_VERTS = 32
#: The ``maxhullvert`` MJX's performance-tuning section suggests.
MAXHULLVERT_HINT = 64

JAX_INTEGRATORS = {
    int(mujoco.mjtIntegrator.mjINT_EULER),
    int(mujoco.mjtIntegrator.mjINT_RK4),
    int(mujoco.mjtIntegrator.mjINT_IMPLICITFAST),
}
SOLVERS = {int(mujoco.mjtSolver.mjSOL_CG), int(mujoco.mjtSolver.mjSOL_NEWTON)}
#: MuJoCo Warp refuses a dense constraint Jacobian above this many dofs (mujoco_warp io.py).
WARP_DENSE_MAX_NV = 60


@dataclass(frozen=True)
class Finding:
    """One thing an MJX implementation would not do (``unsupported``) or do slowly (``slow``)."""

    impl: str  # "jax", "warp" or "jax+warp"
    severity: str  # "unsupported" or "slow"
    message: str

    def line(self) -> str:
        names = {"jax": "MJX-JAX", "warp": "MuJoCo Warp", "jax+warp": "MJX-JAX and MuJoCo Warp"}
        return f"{names[self.impl]}: {self.severity}: {self.message}"


def _type(t: int) -> str:
    return mujoco.mjtGeom(t).name.removeprefix("mjGEOM_").lower()


def collision_pairs(m: mujoco.MjModel) -> list[tuple[int, int]]:
    """Geom pairs MuJoCo's collision filter lets through (contype/conaffinity, bodies welded
    together, parent-child filter, <exclude>, explicit <pair>), lower geom type first: the
    pairs MJX-JAX compiles a collision function for."""
    excluded = set(int(s) for s in m.exclude_signature)
    filterparent = not (int(m.opt.disableflags) & int(mujoco.mjtDisableBit.mjDSBL_FILTERPARENT))
    con = (m.geom_contype | m.geom_conaffinity) != 0
    by_body: dict[int, list[int]] = defaultdict(list)
    for g in range(m.ngeom):
        if con[g]:
            by_body[int(m.geom_bodyid[g])].append(g)
    out: set[tuple[int, int]] = set()
    for i in range(m.npair):
        g1, g2 = int(m.pair_geom1[i]), int(m.pair_geom2[i])
        out.add((g1, g2) if m.geom_type[g1] <= m.geom_type[g2] else (g2, g1))
    bodies = sorted(by_body)
    for i, b1 in enumerate(bodies):
        w1 = int(m.body_weldid[b1])
        w1p = int(m.body_weldid[m.body_parentid[w1]])
        for b2 in bodies[i:]:
            if (b1 << 16) + b2 in excluded:
                continue
            w2 = int(m.body_weldid[b2])
            if w1 == w2:
                continue
            w2p = int(m.body_weldid[m.body_parentid[w2]])
            if filterparent and w1 != 0 and w2 != 0 and (w1 == w2p or w2 == w1p):
                continue
            for g1, g2 in itertools.product(by_body[b1], by_body[b2]):
                if m.geom_type[g1] > m.geom_type[g2]:
                    g1, g2 = g2, g1
                t = (int(m.geom_type[g1]), int(m.geom_type[g2]))
                if t in NO_PAIR:
                    continue
                mask = (m.geom_contype[g1] & m.geom_conaffinity[g2]) | (
                    m.geom_contype[g2] & m.geom_conaffinity[g1]
                )
                if mask:
                    out.add((g1, g2))
    return sorted(out)


def hull_vertices(m: mujoco.MjModel, mesh: int) -> int:
    """Vertices of the mesh's convex hull (what MJX collides), or of the mesh if none."""
    adr = int(m.mesh_graphadr[mesh])
    return int(m.mesh_graph[adr]) if adr >= 0 else int(m.mesh_vertnum[mesh])


def _geom(m: mujoco.MjModel, g: int) -> str:
    return m.geom(g).name or f"#{g} on body '{m.body(m.geom_bodyid[g]).name}'"


def check(m: mujoco.MjModel) -> list[Finding]:
    """Everything in ``m`` MJX-JAX or MuJoCo Warp would refuse or run slowly."""
    out: list[Finding] = []
    pairs = collision_pairs(m)
    missing: dict[tuple[int, int], list[tuple[int, int]]] = defaultdict(list)
    slow_mesh: dict[int, tuple[int, int]] = {}  # mesh id -> (hull verts, limit)
    margin: list[tuple[int, int]] = []
    for g1, g2 in pairs:
        t = (int(m.geom_type[g1]), int(m.geom_type[g2]))
        if t not in JAX_PAIRS:
            missing[t].append((g1, g2))
            continue
        meshes = [g for g in (g1, g2) if int(m.geom_type[g]) == MESH]
        if not meshes:
            continue
        if m.geom_margin[g1] + m.geom_margin[g2] > 0:
            margin.append((g1, g2))
        # a box is a mesh to MJX-JAX: box-mesh is a convex-convex pair too
        convex = all(int(m.geom_type[g]) in (MESH, BOX) for g in (g1, g2))
        limit = MESH_MESH_VERTS if convex else MESH_PRIMITIVE_VERTS
        for g in meshes:
            mid = int(m.geom_dataid[g])
            n = hull_vertices(m, mid)
            if n > limit:
                prev = slow_mesh.get(mid)
                slow_mesh[mid] = (n, min(limit, prev[1]) if prev else limit)
    for (t1, t2), ps in sorted(missing.items()):
        g1, g2 = ps[0]
        out.append(
            Finding(
                "jax",
                "unsupported",
                f"{len(ps)} {_type(t1)}-{_type(t2)} collision pair{'s' if len(ps) > 1 else ''} "
                f"(e.g. geoms '{_geom(m, g1)}' and '{_geom(m, g2)}'): no MJX-JAX collision "
                "function, mjx.put_model raises; MuJoCo Warp collides them",
            )
        )
    for g1, g2 in margin[:1]:
        out.append(
            Finding(
                "jax",
                "unsupported",
                f"{len(margin)} mesh collision pair(s) with a margin (e.g. '{_geom(m, g1)}' and "
                f"'{_geom(m, g2)}'): MJX-JAX has no margin/gap for meshes",
            )
        )
    for mid, (n, limit) in sorted(slow_mesh.items()):
        against = "a mesh or box" if limit == MESH_MESH_VERTS else "a primitive"
        out.append(
            Finding(
                "jax",
                "slow",
                f"mesh '{m.mesh(mid).name}': convex hull of {n} vertices collides with {against} "
                f"(MJX-JAX's guidance: at most {limit}); set maxhullvert={MAXHULLVERT_HINT} "
                "or simplify it",
            )
        )
    o = m.opt
    if int(o.solver) not in SOLVERS:
        out.append(Finding("jax+warp", "unsupported", f"solver {mujoco.mjtSolver(o.solver).name}"))
    if int(o.integrator) not in JAX_INTEGRATORS:
        out.append(
            Finding("jax", "unsupported", f"integrator {mujoco.mjtIntegrator(o.integrator).name}")
        )
    if int(o.integrator) == int(mujoco.mjtIntegrator.mjINT_IMPLICIT):
        out.append(Finding("warp", "unsupported", "integrator mjINT_IMPLICIT"))
    if int(o.jacobian) == int(mujoco.mjtJacobian.mjJAC_DENSE) and m.nv > WARP_DENSE_MAX_NV:
        out.append(
            Finding(
                "warp",
                "unsupported",
                f"jacobian = dense with nv = {m.nv} (MuJoCo Warp: at most {WARP_DENSE_MAX_NV})",
            )
        )
    if int(o.cone) == int(mujoco.mjtCone.mjCONE_ELLIPTIC) and (m.geom_condim == 1).any():
        out.append(Finding("jax", "unsupported", "condim 1 geoms with the elliptic friction cone"))
    return out


def ok_line(npairs: int) -> str:
    """The line printed when :func:`check` finds nothing."""
    return (
        f"MJX-JAX and MuJoCo Warp: nothing unsupported ({npairs} collision pairs, each with an "
        "MJX-JAX collision function; no mesh past MJX-JAX's size guidance)"
    )
