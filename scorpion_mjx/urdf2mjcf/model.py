"""The converter's intermediate model: one :class:`BodySpec` per URDF link, in MJCF terms.

Everything a writer needs is computed here once (frames, joints, inertials, geoms, contact
bits, materials, mesh assets); :mod:`writer` only formats it.
"""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass, field

import numpy as np

from scorpion_mjx.urdf2mjcf.config import ConversionConfig
from scorpion_mjx.urdf2mjcf.errors import Issues, URDFConversionError
from scorpion_mjx.urdf2mjcf.meshes import MeshLibrary, resolve_mesh
from scorpion_mjx.urdf2mjcf.parsing import ParsedURDF
from scorpion_mjx.urdf2mjcf.spatial import clean_relative, fmt, quat_to_mat, rpy_to_mat

WORLD = "world"
#: MuJoCo's mjMINVAL: a moving body needs mass and principal moments at least this large.
MIN_VAL = 1e-15
#: MuJoCo 4.1 refuses a full inertia tensor with an eigenvalue below about this
#: ("inertia must have positive eigenvalues"; measured: 1.1e-14 passes, 9e-15 fails).
MIN_EIGENVALUE = 1e-14


@dataclass
class JointSpec:
    name: str
    urdf_type: str
    mjcf_type: str  # hinge, slide, ball, free
    axis: np.ndarray
    range: tuple[float, float] | None
    armature: float
    damping: float
    frictionloss: float


@dataclass
class GeomSpec:
    name: str
    kind: str  # "visual" or "collision"
    type: str  # box, cylinder, capsule, sphere, mesh
    size: tuple[float, ...] | None
    mesh: str | None
    pos: np.ndarray
    quat: np.ndarray
    material: str | None = None
    contype: int | None = None  # None: class default
    conaffinity: int | None = None
    friction: tuple[float, ...] | None = None


@dataclass
class SiteSpec:
    name: str
    pos: np.ndarray
    quat: np.ndarray


@dataclass
class InertialSpec:
    pos: np.ndarray
    mass: float
    fullinertia: np.ndarray  # ixx iyy izz ixy ixz iyz in the body frame
    point: bool = False  # all-zero URDF tensor: written as diaginertia="0 0 0" (a point mass)

    def is_full(self) -> bool:
        """Mass and three principal moments above mjMINVAL: MuJoCo can move a body with it."""
        if self.point or self.mass < MIN_VAL:
            return False
        f = self.fullinertia
        tensor = np.array([[f[0], f[3], f[4]], [f[3], f[1], f[5]], [f[4], f[5], f[2]]])
        return bool(np.linalg.eigvalsh(tensor)[0] >= MIN_VAL)


@dataclass
class BodySpec:
    name: str
    parent: str | None  # None for the root
    pos: np.ndarray
    quat: np.ndarray
    joints: list[JointSpec]  # [] welded; 3 for a planar joint (slide, slide, hinge)
    inertial: InertialSpec | None
    geoms: list[GeomSpec] = field(default_factory=list)
    sites: list[SiteSpec] = field(default_factory=list)
    children: list[str] = field(default_factory=list)
    moving: bool = False


@dataclass
class RobotSpec:
    """All bodies (dict order = depth-first MJCF order) plus assets."""

    urdf: ParsedURDF
    bodies: dict[str, BodySpec]
    root: str
    world_root: bool  # the URDF root link is named "world": its children are top-level
    materials: dict[str, tuple[float, ...]]  # used materials: name -> rgba
    meshes: MeshLibrary
    free_joint: JointSpec | None
    skipped_geoms: list[str] = field(default_factory=list)  # zero-size shapes, dropped
    warnings: list[str] = field(default_factory=list)

    def body_order(self) -> list[str]:
        return list(self.bodies)

    def joint(self, name: str) -> JointSpec | None:
        """The body joint named ``name`` (a URDF joint, or one of a planar joint's three)."""
        for b in self.bodies.values():
            for j in b.joints:
                if j.name == name:
                    return j
        return None


def joint_range(joint, issues: Issues) -> tuple[float, float] | None:
    """A revolute / prismatic joint's range, or None for unlimited, as MuJoCo's URDF import
    reads ``<limit>``: both ``lower`` and ``upper`` given with lower < upper; anything else is
    unlimited, with a warning (``lower > upper``, PyBullet's convention for "unlimited", is an
    error in strict mode)."""
    lim = joint.limit
    lo = lim.lower if lim is not None else None
    hi = lim.upper if lim is not None else None
    w = f"joint '{joint.name}' ({joint.type})"
    if lo is None and hi is None:
        issues.warn(f"{w} has no <limit> range (lower = upper = 0); converted without limits")
        return None
    if lo is None or hi is None:
        given = "lower" if hi is None else "upper"
        issues.warn(
            f"{w} <limit> gives only '{given}'; converted without limits (as MuJoCo's import)"
        )
        return None
    lo, hi = float(lo), float(hi)
    if lo < hi:
        return (lo, hi)
    if lo == hi:
        issues.warn(
            f"{w} has no <limit> range (lower = upper = {fmt(lo)}); converted without limits"
        )
        return None
    issues.lenient(
        f"joint '{joint.name}' <limit>: lower {fmt(lo)} > upper {fmt(hi)}",
        "converted without limits (PyBullet's convention for an unlimited joint; MuJoCo's "
        "import does the same)",
    )
    return None


def z_frame(axis: np.ndarray) -> np.ndarray:
    """Rotation whose z column is ``axis`` (MuJoCo's mjuu_z2quat): a planar joint's frame."""
    z = np.array([0.0, 0.0, 1.0])
    v = np.cross(z, axis)
    s = float(np.linalg.norm(v))
    v = np.array([1.0, 0.0, 0.0]) if s < 1e-10 else v / s
    ang = np.arctan2(s, axis[2])
    q = np.concatenate([[np.cos(ang / 2)], np.sin(ang / 2) * v])
    return quat_to_mat(q)


def _match(name: str, patterns) -> bool:
    return any(fnmatch.fnmatchcase(name, p) for p in patterns)


def _joint_overrides(cfg: ConversionConfig, name: str) -> dict[str, float]:
    out: dict[str, float] = {}
    table = cfg.joint_overrides
    for pat in sorted(table):
        if pat != name and fnmatch.fnmatchcase(name, pat):
            out.update(table[pat])
    if name in table:
        out.update(table[name])
    return out


def _inertial(urdf: ParsedURDF, link: str, balance: bool, issues: Issues) -> InertialSpec | None:
    """A link's inertial as MuJoCo's URDF import reads it: none, or mass 0 and an all-zero
    tensor -> none; an all-zero tensor with a mass -> a point mass (MuJoCo's "undefined"
    inertia, diaginertia 0); any other tensor, with or without a mass, is kept and must have
    positive eigenvalues and satisfy the triangle inequality (else MuJoCo refuses it)."""
    inert = urdf.inertials.get(link)
    mass = inert.mass if inert is not None else 0.0
    if mass < 0:
        raise URDFConversionError(f"link '{link}' has negative mass {mass}")
    if inert is None or (mass == 0 and not np.any(inert.inertia)):
        return None
    inertia = inert.inertia
    if not np.any(inertia):
        issues.warn(
            f"link '{link}' has mass {fmt(mass)} but an all-zero <inertia>: a point mass "
            "(diaginertia 0 0 0, as MuJoCo's import)"
        )
        return InertialSpec(
            pos=inert.xyz.copy(), mass=float(mass), fullinertia=np.zeros(6), point=True
        )
    ev = np.linalg.eigvalsh(inertia)
    if ev[0] < MIN_EIGENVALUE:
        raise URDFConversionError(
            f"link '{link}' <inertial><inertia> is not positive definite "
            f"(principal moments {', '.join(fmt(e) for e in ev)}; MuJoCo needs each above "
            f"{fmt(MIN_EIGENVALUE)}, or all six values 0 for a point mass)"
        )
    a, b, c = ev
    if not balance and a + b < c - 1e-9 * (a + b + c):
        raise URDFConversionError(
            f"link '{link}' <inertial><inertia> violates the triangle inequality "
            f"(principal moments {fmt(a)} + {fmt(b)} < {fmt(c)}; set balance_inertia = true "
            "to let MuJoCo fix it)"
        )
    rot = rpy_to_mat(inert.rpy)
    full = clean_relative(rot @ inertia @ rot.T)
    full = 0.5 * (full + full.T)
    six = np.array([full[0, 0], full[1, 1], full[2, 2], full[0, 1], full[0, 2], full[1, 2]])
    return InertialSpec(pos=inert.xyz.copy(), mass=float(mass), fullinertia=six)


def _welded(bodies: dict[str, BodySpec], name: str) -> list[str]:
    """``name`` and the bodies welded to it (reached through fixed joints only)."""
    out, stack = [], [name]
    while stack:
        b = stack.pop()
        out.append(b)
        stack.extend(c for c in bodies[b].children if not bodies[c].joints)
    return out


def _can_move(bodies: dict[str, BodySpec], name: str) -> tuple[bool, float]:
    """MuJoCo's rule for a moving body: it, or a body welded to it, has a mass and three
    principal moments above mjMINVAL. Returns (ok, mass of the welded group)."""
    group = _welded(bodies, name)
    mass = sum(bodies[b].inertial.mass for b in group if bodies[b].inertial is not None)
    ok = any(bodies[b].inertial is not None and bodies[b].inertial.is_full() for b in group)
    return ok, mass


def _check_moving(bodies: dict[str, BodySpec], name: str, why: str) -> None:
    ok, mass = _can_move(bodies, name)
    if ok:
        return
    welded = len(_welded(bodies, name)) > 1
    if mass == 0:
        also = " (nor do the links welded to it)" if welded else ""
        raise URDFConversionError(
            f"link '{name}' moves ({why}) but has mass 0{also}; give it an <inertial> with a "
            "positive <mass>"
        )
    who = "neither it nor a link welded to it has" if welded else "it has no"
    raise URDFConversionError(
        f"link '{name}' moves ({why}) but {who} inertia with three positive principal moments "
        f"(MuJoCo moves a body only if one of its welded links has mass and inertia above "
        f"{fmt(MIN_VAL)})"
    )


def _origin(T) -> tuple[np.ndarray, np.ndarray]:
    """yourdfpy 4x4 origin -> (pos, quat). The rpy is re-read for an exact quaternion."""
    if T is None:
        return np.zeros(3), np.array([1.0, 0, 0, 0])
    import mujoco

    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(T[:3, :3]).reshape(-1))
    q /= np.linalg.norm(q)
    if q[0] < 0:
        q = -q
    return np.array(T[:3, 3], dtype=float), q


def _material_name(rgba) -> str:
    return "rgba_" + "_".join(fmt(c) for c in rgba)


def _body_joints(pj, cfg: ConversionConfig, issues: Issues) -> list[JointSpec]:
    """The MJCF joints of a movable URDF joint: one hinge / slide / ball, or MuJoCo's three
    for a planar joint (``<name>_TX``, ``_TY`` slides in the plane, ``_RZ`` hinge about its
    normal, as MuJoCo's import names them)."""
    axis = np.array(pj.axis if pj.axis is not None else (1.0, 0, 0), dtype=float)
    axis = axis / np.linalg.norm(axis)
    damping, friction = cfg.joint_damping, cfg.joint_frictionloss
    if pj.dynamics is not None:
        if pj.dynamics.damping is not None:
            damping = float(pj.dynamics.damping)
        if pj.dynamics.friction is not None:
            friction = float(pj.dynamics.friction)
    vals = {"armature": cfg.joint_armature, "damping": damping, "frictionloss": friction}
    vals.update(_joint_overrides(cfg, pj.name))
    arm, damp, fric = (float(vals[k]) for k in ("armature", "damping", "frictionloss"))
    if pj.type in ("revolute", "prismatic"):
        rng = joint_range(pj, issues)
        mjcf = "slide" if pj.type == "prismatic" else "hinge"
        return [JointSpec(pj.name, pj.type, mjcf, axis, rng, arm, damp, fric)]
    if pj.type == "continuous":
        return [JointSpec(pj.name, pj.type, "hinge", axis, None, arm, damp, fric)]
    lim = pj.limit
    lo = lim.lower if lim is not None else None
    hi = lim.upper if lim is not None else None
    if pj.type == "spherical":
        rng = None
        if lo is not None and hi is not None and lo < hi:
            if lo != 0:
                raise URDFConversionError(
                    f"joint '{pj.name}' (spherical) <limit lower={fmt(lo)}>: a MuJoCo ball joint "
                    "limits only its rotation angle, so lower must be 0 (upper: the largest "
                    "angle)"
                )
            rng = (0.0, float(hi))
        return [JointSpec(pj.name, pj.type, "ball", axis, rng, arm, damp, fric)]
    # planar
    R = z_frame(axis)
    rng = None
    if lo is not None and hi is not None and lo < hi:
        rng = (float(lo), float(hi))
        issues.warn(
            f"joint '{pj.name}' (planar) <limit>: applied to its x slide '{pj.name}_TX' only, "
            "as MuJoCo's import does"
        )
    return [
        JointSpec(f"{pj.name}_TX", pj.type, "slide", R[:, 0], rng, arm, damp, fric),
        JointSpec(f"{pj.name}_TY", pj.type, "slide", R[:, 1], None, arm, damp, fric),
        JointSpec(f"{pj.name}_RZ", pj.type, "hinge", axis, None, arm, damp, fric),
    ]


def build_robot(urdf: ParsedURDF, cfg: ConversionConfig, issues: Issues) -> RobotSpec:
    """Turn a parsed URDF into body specs (no loops / actuators yet)."""
    world_root = urdf.root == WORLD
    meshes = MeshLibrary()
    materials: dict[str, tuple[float, ...]] = {}
    bodies: dict[str, BodySpec] = {}

    # geom names: URDF name if it's unique across the robot, else <link>_<kind>[_i]
    counts: dict[str, int] = {}
    for link in urdf.robot.links:
        for g in [*link.visuals, *link.collisions]:
            if g.name:
                counts[g.name] = counts.get(g.name, 0) + 1
    used_names: set[str] = set()
    skipped: list[str] = []

    def geom_name(link: str, kind: str, i: int, n: int, given: str | None) -> str:
        if given and counts.get(given) == 1 and given not in used_names:
            name = given
        else:
            name = f"{link}_{kind}" if n == 1 else f"{link}_{kind}_{i}"
            k = 1
            while name in used_names or (name in counts and name != given):
                name = f"{link}_{kind}_{i}_{k}"
                k += 1
        used_names.add(name)
        return name

    for link_name in urdf.dfs_links():
        link = urdf.links[link_name]
        pj = urdf.parent_joint.get(link_name)
        is_root = pj is None
        joints: list[JointSpec] = []
        if is_root:
            pos, quat = np.zeros(3), np.array([1.0, 0, 0, 0])
        else:
            pos, quat = _origin(pj.origin)
            if pj.type == "floating":
                if pj.parent != urdf.root or not world_root:
                    raise URDFConversionError(
                        f"joint '{pj.name}' is floating; MuJoCo free joints must be top-level, so "
                        "only a floating joint from a root link named 'world' is supported "
                        "(or drop it and use free_joint = true)"
                    )
                joints = [JointSpec(pj.name, "floating", "free", np.zeros(3), None, 0, 0, 0)]
            elif pj.type != "fixed":
                joints = _body_joints(pj, cfg, issues)
        body = BodySpec(
            name=link_name,
            parent=None if is_root else pj.parent,
            pos=pos,
            quat=quat,
            joints=joints,
            inertial=_inertial(urdf, link_name, cfg.balance_inertia, issues),
            moving=bool(joints),
        )
        if not is_root:
            bodies[pj.parent].children.append(link_name)

        # geoms
        floor_ok = _match(link_name, cfg.floor_contact_links)
        friction = None
        for pat in sorted(cfg.link_friction):
            if pat != link_name and fnmatch.fnmatchcase(link_name, pat):
                friction = cfg.link_friction[pat]
        if link_name in cfg.link_friction:
            friction = cfg.link_friction[link_name]
        kinds = [("collision", link.collisions)]
        if cfg.keep_visual:
            kinds.insert(0, ("visual", link.visuals))
        for kind, items in kinds:
            for i, g in enumerate(items):
                where = f"link '{link_name}' <{kind}> #{i}"
                gpos, gquat = _origin(g.origin)
                geo = g.geometry
                mesh = size = None
                if geo.box is not None:
                    gtype, size = "box", tuple(0.5 * float(s) for s in geo.box.size)
                elif geo.cylinder is not None:
                    capsule = (link_name, kind, i) in urdf.capsules
                    gtype = "capsule" if capsule else "cylinder"
                    size = (float(geo.cylinder.radius), 0.5 * float(geo.cylinder.length))
                elif geo.sphere is not None:
                    gtype, size = "sphere", (float(geo.sphere.radius),)
                else:
                    gtype = "mesh"
                    src = resolve_mesh(
                        geo.mesh.filename,
                        urdf.directory,
                        cfg.package_dirs,
                        where,
                        cfg.mesh_search_path,
                    )
                    scale = geo.mesh.scale if geo.mesh.scale is not None else (1.0, 1.0, 1.0)
                    scale = np.atleast_1d(np.asarray(scale, dtype=float))
                    mesh = meshes.add(src, scale, where).name
                if size is not None and min(size) < 0:
                    raise URDFConversionError(f"{where}: <{gtype}> sizes must be positive")
                if size is not None and min(size) == 0:
                    skipped.append(where)  # a zero-size shape has no surface: drop it
                    issues.warn(f"{where}: zero-size <{gtype}> dropped")
                    continue
                spec = GeomSpec(
                    name=geom_name(link_name, kind, i, len(items), g.name),
                    kind=kind,
                    type=gtype,
                    size=size,
                    mesh=mesh,
                    pos=gpos,
                    quat=gquat,
                )
                if kind == "visual":
                    spec.material = _visual_material(urdf, g, materials)
                else:
                    if floor_ok:
                        spec.conaffinity = 1
                        if cfg.self_collision:
                            spec.contype = 1
                    spec.friction = friction
                body.geoms.append(spec)
        bodies[link_name] = body

    for b in bodies.values():
        if b.joints:
            _check_moving(bodies, b.name, f"joint '{urdf.parent_joint[b.name].name}'")
    free = None
    if cfg.free_joint and not world_root:
        ok, mass = _can_move(bodies, urdf.root)
        if mass == 0:
            issues.lenient(
                f"link '{urdf.root}' is the floating root (free_joint = true) but has mass 0, "
                "as have the links welded to it",
                "its base is fixed to the world instead (a massless base is static in MuJoCo's "
                "import and in PyBullet)",
            )
        else:
            _check_moving(bodies, urdf.root, "the floating root")
            free = JointSpec(
                cfg.free_joint_name_for(urdf.root), "floating", "free", np.zeros(3), None, 0, 0, 0
            )
            bodies[urdf.root].moving = True
    return RobotSpec(
        urdf,
        bodies,
        urdf.root,
        world_root,
        dict(sorted(materials.items())),
        meshes,
        free,
        skipped_geoms=skipped,
        warnings=issues.warnings,
    )


def _visual_material(urdf: ParsedURDF, visual, used: dict[str, tuple[float, ...]]) -> str | None:
    m = visual.material
    if m is None:
        return None
    rgba = None
    if m.color is not None:
        rgba = tuple(float(c) for c in m.color.rgba)
    elif m.name and m.name in urdf.materials:
        rgba = urdf.materials[m.name]
    if rgba is None:
        return None
    name = m.name or _material_name(rgba)
    if name in used and used[name] != rgba:
        name = f"{name}_{_material_name(rgba)}"
    used[name] = rgba
    return name
