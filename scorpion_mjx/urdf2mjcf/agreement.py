"""Agreement with MuJoCo's own URDF import (``mujoco.MjModel.from_xml_path`` on the URDF).

For a tree URDF both the converter and MuJoCo's importer build a body tree; :func:`compare`
checks that the two trees are the same robot: body names, joint names / types / limits /
damping / friction, masses, centres of mass, full inertia tensors, mimic equalities, and the
world poses of every body and joint axis at q = 0 and at random q, plus the joint-space mass
matrix at those q. Four variants exist: fixed or floating base, static bodies fused or not.

MuJoCo reads the URDF as given, with three edits to a temporary copy, all made to the text (so
MuJoCo's own XML parser judges the file): mesh paths are made absolute by the converter's
resolver (``package://``, search path), meshes MuJoCo cannot read (DAE) are replaced by the
converter's STL of them, and a ``<mujoco><compiler .../></mujoco>`` element sets the compiler
options of the variant. For a floating base, a ``world`` link and a ``floating`` joint to the
root are added, which is how a URDF asks MuJoCo's importer for a free joint.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from scorpion_mjx.urdf2mjcf.config import ConversionConfig
from scorpion_mjx.urdf2mjcf.converter import convert, mujoco_warnings
from scorpion_mjx.urdf2mjcf.errors import URDFConversionError
from scorpion_mjx.urdf2mjcf.meshes import NATIVE, convert_to_stl, resolve_mesh

#: Absolute tolerance on poses (m, rotation-matrix entries), axes and joint ranges.
POSE_TOL = 1e-6
#: Relative tolerance on masses, inertia tensors and the mass matrix (of the largest entry).
INERTIA_TOL = 1e-6
#: Random joint configurations compared per variant (besides q = 0).
N_RANDOM_Q = 5

_MESH_FILENAME = re.compile(rb"(<mesh\b[^>]*?\bfilename\s*=\s*)([\"'])(.*?)\2", re.S)
_ROBOT_OPEN = re.compile(rb"<robot\b[^>]*?(?<!/)>", re.S)


@dataclass(frozen=True)
class Variant:
    """One way to compare: a floating or fixed base, static bodies fused or kept."""

    floating: bool
    fuse: bool

    @property
    def label(self) -> str:
        return f"{'floating' if self.floating else 'fixed'}/{'fused' if self.fuse else 'unfused'}"


VARIANTS = tuple(Variant(fl, fu) for fl in (False, True) for fu in (False, True))


@dataclass
class Agreement:
    """What :func:`compare` found for one variant: the worst errors and every mismatch."""

    variant: Variant
    nbody: int = 0
    njnt: int = 0
    pose_err: float = 0.0  # worst |pos| (m) / rotation entry / axis / anchor difference
    inertia_err: float = 0.0  # worst mass / inertia / mass-matrix difference, relative
    mismatches: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.mismatches


# --------------------------------------------------------------------------------------------
# MuJoCo's import


def mujoco_urdf_text(
    urdf: Path,
    workdir: Path,
    cfg: ConversionConfig,
    compiler: dict[str, str],
    floating_root: str | None = None,
) -> bytes:
    """The URDF's bytes with absolute mesh paths (DAE and other formats MuJoCo cannot read
    replaced by STL files written to ``workdir``), a ``<mujoco><compiler>`` element and, if
    ``floating_root`` is given, a floating joint from a new ``world`` link to that link."""
    data = urdf.read_bytes()
    cache: dict[bytes, bytes] = {}

    def mesh_path(match: re.Match) -> bytes:
        uri = match.group(3)
        if uri not in cache:
            new = uri
            try:
                src = resolve_mesh(
                    uri.decode(), urdf.parent, cfg.package_dirs, "", cfg.mesh_search_path
                )
                if src.suffix.lower() not in NATIVE:
                    out = workdir / f"mesh{len(cache)}_{re.sub(r'[^A-Za-z0-9]', '_', src.stem)}.stl"
                    out.write_bytes(convert_to_stl(src, ""))
                    src = out
                new = str(src.resolve()).encode()
            except (URDFConversionError, UnicodeDecodeError):
                pass  # left as written: MuJoCo says what it makes of it
            cache[uri] = new
        return match.group(1) + match.group(2) + cache[uri] + match.group(2)

    data = _MESH_FILENAME.sub(mesh_path, data)
    attrs = " ".join(f'{k}="{v}"' for k, v in compiler.items())
    block = f"<mujoco><compiler {attrs}/></mujoco>".encode()
    m = _ROBOT_OPEN.search(data)
    if m is None:
        return data  # not a URDF MuJoCo can read: let it say so
    data = data[: m.end()] + block + data[m.end() :]
    if floating_root is not None:
        end = data.rfind(b"</robot>")
        extra = (
            f'<link name="world"/><joint name="{floating_root}_free_joint" type="floating">'
            f'<parent link="world"/><child link="{floating_root}"/></joint>'
        ).encode()
        data = data[:end] + extra + data[end:]
    return data


def mujoco_import(
    urdf: Path,
    workdir: Path,
    cfg: ConversionConfig,
    compiler: dict[str, str],
    floating_root: str | None = None,
) -> mujoco.MjModel:
    """MuJoCo's import of ``urdf`` (see :func:`mujoco_urdf_text`); raises ValueError with
    MuJoCo's message if MuJoCo refuses it."""
    workdir.mkdir(parents=True, exist_ok=True)
    path = workdir / urdf.name
    path.write_bytes(mujoco_urdf_text(urdf, workdir, cfg, compiler, floating_root))
    with mujoco_warnings():  # MuJoCo's import warnings (equal limits, ignored mimics): quiet
        return mujoco.MjModel.from_xml_path(str(path))


def default_compiler() -> dict[str, str]:
    """MuJoCo's URDF defaults, except that mesh paths are taken as written (absolute)."""
    return {"strippath": "false"}


def variant_compiler(cfg: ConversionConfig, variant: Variant) -> dict[str, str]:
    """Compiler options under which MuJoCo's import is what the converter writes: URDF
    inertials only (no mass from geoms), visual geoms dropped, fusion as in the variant."""
    return {
        "strippath": "false",
        "discardvisual": "true",
        "inertiafromgeom": "false",
        "balanceinertia": "true" if cfg.balance_inertia else "false",
        "fusestatic": "true" if variant.fuse else "false",
    }


# --------------------------------------------------------------------------------------------
# comparison


def body_inertia(m: mujoco.MjModel, i: int) -> np.ndarray:
    """Body ``i``'s inertia tensor in its body frame (about the centre of mass)."""
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, m.body_iquat[i])
    R = R.reshape(3, 3)
    return R @ np.diag(m.body_inertia[i]) @ R.T


def _joints(m: mujoco.MjModel) -> dict[str, int]:
    """Named joints other than free joints (whose names differ by convention)."""
    out = {}
    for j in range(m.njnt):
        if m.jnt_type[j] != mujoco.mjtJoint.mjJNT_FREE:
            out[m.joint(j).name] = j
    return out


def _free(m: mujoco.MjModel) -> list[int]:
    return [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]


def _random_q(m: mujoco.MjModel, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """A random configuration by joint name; free joints under the key ``""``."""
    q: dict[str, np.ndarray] = {}
    T = mujoco.mjtJoint
    for j in range(m.njnt):
        t = m.jnt_type[j]
        if t in (T.mjJNT_HINGE, T.mjJNT_SLIDE):
            if m.jnt_limited[j]:
                lo, hi = m.jnt_range[j]
            else:
                lo, hi = (-np.pi, np.pi) if t == T.mjJNT_HINGE else (-1.0, 1.0)
            q[m.joint(j).name] = np.array([rng.uniform(lo, hi)])
        elif t == T.mjJNT_BALL:
            v = rng.normal(size=4)
            q[m.joint(j).name] = v / np.linalg.norm(v)
        else:
            v = rng.normal(size=4)
            q[""] = np.concatenate([rng.uniform(-1, 1, 3), v / np.linalg.norm(v)])
    return q


def _set_q(m: mujoco.MjModel, d: mujoco.MjData, q: dict[str, np.ndarray]) -> None:
    d.qpos[:] = m.qpos0
    for j in range(m.njnt):
        a = m.jnt_qposadr[j]
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            d.qpos[a : a + 7] = q.get("", [0, 0, 0, 1, 0, 0, 0])
        elif m.joint(j).name in q:
            v = q[m.joint(j).name]
            d.qpos[a : a + len(v)] = v
    mujoco.mj_forward(m, d)


def _dof_order(ours: mujoco.MjModel, ref: mujoco.MjModel) -> np.ndarray:
    """For each of ref's dofs the matching dof of ours (by joint name; free joints in order)."""
    perm = np.zeros(ref.nv, dtype=int)
    oj, of = _joints(ours), _free(ours)
    for j in range(ref.njnt):
        if ref.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            k = of[_free(ref).index(j)]
        else:
            k = oj[ref.joint(j).name]
        n = {0: 6, 1: 3}.get(int(ref.jnt_type[j]), 1)
        a, b = ref.jnt_dofadr[j], ours.jnt_dofadr[k]
        perm[a : a + n] = np.arange(b, b + n)
    return perm


def _mimics(m: mujoco.MjModel) -> set[tuple[str, str, float, float]]:
    out = set()
    for e in range(m.neq):
        if m.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT:
            j1 = m.joint(m.eq_obj1id[e]).name
            j2 = m.joint(m.eq_obj2id[e]).name
            out.add((j1, j2, round(float(m.eq_data[e][0]), 9), round(float(m.eq_data[e][1]), 9)))
    return out


def compare(ours: mujoco.MjModel, ref: mujoco.MjModel, variant: Variant) -> Agreement:
    """Compare the converter's model with MuJoCo's import of the same URDF."""
    res = Agreement(variant, nbody=int(ref.nbody), njnt=int(ref.njnt))
    bad = res.mismatches

    def worse(kind: str, err: float) -> None:
        if kind == "pose":
            res.pose_err = max(res.pose_err, float(err))
        else:
            res.inertia_err = max(res.inertia_err, float(err))

    B = mujoco.mjtObj.mjOBJ_BODY
    ob = {mujoco.mj_id2name(ours, B, i) for i in range(ours.nbody)}
    rb = {mujoco.mj_id2name(ref, B, i) for i in range(ref.nbody)}
    if ob != rb:
        bad.append(f"bodies differ: only ours {sorted(ob - rb)}, only MuJoCo's {sorted(rb - ob)}")
        return res
    oj, rj = _joints(ours), _joints(ref)
    if sorted(oj) != sorted(rj):
        bad.append(
            f"joints differ: only ours {sorted(set(oj) - set(rj))}, only MuJoCo's "
            f"{sorted(set(rj) - set(oj))}"
        )
        return res
    if len(_free(ours)) != len(_free(ref)):
        bad.append(f"free joints: ours {len(_free(ours))}, MuJoCo's {len(_free(ref))}")
        return res
    for name, i in rj.items():
        k = oj[name]
        if ours.jnt_type[k] != ref.jnt_type[i]:
            bad.append(f"joint '{name}': type {ours.jnt_type[k]} vs {ref.jnt_type[i]}")
            continue
        if bool(ours.jnt_limited[k]) != bool(ref.jnt_limited[i]):
            bad.append(
                f"joint '{name}': limited {bool(ours.jnt_limited[k])} vs {bool(ref.jnt_limited[i])}"
            )
        elif ref.jnt_limited[i]:
            e = float(np.max(np.abs(ours.jnt_range[k] - ref.jnt_range[i])))
            worse("pose", e)
            if e > POSE_TOL:
                bad.append(f"joint '{name}': range {ours.jnt_range[k]} vs {ref.jnt_range[i]}")
        for attr in ("dof_damping", "dof_frictionloss", "dof_armature"):
            a = getattr(ours, attr)[ours.jnt_dofadr[k]]
            b = getattr(ref, attr)[ref.jnt_dofadr[i]]
            if abs(a - b) > INERTIA_TOL * max(1.0, abs(b)):
                bad.append(f"joint '{name}': {attr} {a} vs {b}")
    if _mimics(ours) != _mimics(ref):
        bad.append(
            f"mimic equalities differ: ours {sorted(_mimics(ours))}, MuJoCo's "
            f"{sorted(_mimics(ref))}"
        )

    for i in range(1, ref.nbody):
        name = ref.body(i).name
        k = ours.body(name).id
        scale = max(1.0, float(ref.body_mass[i]))
        e = abs(float(ours.body_mass[k] - ref.body_mass[i])) / scale
        worse("inertia", e)
        if e > INERTIA_TOL:
            bad.append(f"body '{name}': mass {ours.body_mass[k]} vs {ref.body_mass[i]}")
            continue
        Io, Ir = body_inertia(ours, k), body_inertia(ref, i)
        if ref.body_mass[i] > 0 or np.any(Ir) or np.any(Io):
            e = float(np.max(np.abs(ours.body_ipos[k] - ref.body_ipos[i])))
            worse("pose", e)
            if e > POSE_TOL:
                bad.append(
                    f"body '{name}': centre of mass {ours.body_ipos[k]} vs {ref.body_ipos[i]}"
                )
            e = float(np.max(np.abs(Io - Ir))) / max(float(np.max(np.abs(Ir))), 1e-300)
            if np.max(np.abs(Ir)) == 0:
                e = float(np.max(np.abs(Io)))
            worse("inertia", e)
            if e > INERTIA_TOL:
                bad.append(
                    f"body '{name}': inertia {np.round(Io, 9).tolist()} vs "
                    f"{np.round(Ir, 9).tolist()}"
                )
    if bad:
        return res

    do, dr = mujoco.MjData(ours), mujoco.MjData(ref)
    perm = _dof_order(ours, ref)
    rng = np.random.default_rng(0)
    Mo, Mr = np.zeros((ours.nv, ours.nv)), np.zeros((ref.nv, ref.nv))
    for trial in range(N_RANDOM_Q + 1):
        q = {} if trial == 0 else _random_q(ref, rng)
        _set_q(ref, dr, q)
        _set_q(ours, do, q)
        for i in range(1, ref.nbody):
            k = ours.body(ref.body(i).name).id
            e = max(
                float(np.max(np.abs(do.xpos[k] - dr.xpos[i]))),
                float(np.max(np.abs(do.xmat[k] - dr.xmat[i]))),
            )
            worse("pose", e)
            if e > POSE_TOL:
                bad.append(
                    f"body '{ref.body(i).name}': world pose differs by {e:.3g} at "
                    f"{'q = 0' if trial == 0 else f'random q #{trial}'}"
                )
        for name, i in rj.items():
            k = oj[name]
            e = max(
                float(np.max(np.abs(do.xaxis[k] - dr.xaxis[i]))),
                float(np.max(np.abs(do.xanchor[k] - dr.xanchor[i]))),
            )
            worse("pose", e)
            if e > POSE_TOL:
                bad.append(f"joint '{name}': world axis / anchor differs by {e:.3g}")
        if ref.nv:
            mujoco.mj_fullM(ours, do, Mo)
            mujoco.mj_fullM(ref, dr, Mr)
            e = float(np.max(np.abs(Mo[np.ix_(perm, perm)] - Mr))) / max(
                float(np.max(np.abs(Mr))), 1e-300
            )
            worse("inertia", e)
            if e > INERTIA_TOL:
                bad.append(f"mass matrix differs by {e:.3g} (relative)")
        if len(bad) > 20:
            break
    return res


@dataclass
class FileAgreement:
    """One URDF: does MuJoCo load it, does the converter, and do they agree per variant."""

    urdf: Path
    empty: bool = False  # no <link>: nothing to convert (MuJoCo's import gives an empty model)
    mujoco_error: str | None = None  # MuJoCo's import with its defaults refused the file
    convert_error: str | None = None  # the converter refused it (default settings)
    warnings: list[str] = field(default_factory=list)
    variants: list[Agreement] = field(default_factory=list)
    skipped: dict[str, str] = field(default_factory=dict)  # variant label -> why not compared

    @property
    def mujoco_loads(self) -> bool:
        return self.mujoco_error is None

    @property
    def converts(self) -> bool:
        return self.convert_error is None

    @property
    def agrees(self) -> bool:
        return bool(self.variants) and all(v.ok for v in self.variants)

    @property
    def passed(self) -> bool:
        """MuJoCo loads it: the converter converts it and agrees. MuJoCo refuses it: the
        converter refuses it too (an error naming the element) or converts it (what MuJoCo
        cannot read). No <link> at all: the converter says so."""
        if self.empty:
            return not self.converts
        if self.mujoco_loads:
            return self.converts and self.agrees
        return True

    @property
    def nbody(self) -> int:
        return max((v.nbody for v in self.variants), default=0)

    @property
    def pose_err(self) -> float:
        return max((v.pose_err for v in self.variants), default=0.0)

    @property
    def inertia_err(self) -> float:
        return max((v.inertia_err for v in self.variants), default=0.0)


def _one_line(e: BaseException) -> str:
    return " ".join(str(e).split())


def check_file(
    urdf: str | Path,
    workdir: str | Path,
    cfg: ConversionConfig | None = None,
    variants: tuple[Variant, ...] = VARIANTS,
) -> FileAgreement:
    """Load ``urdf`` with MuJoCo's importer and with the converter (``cfg``, default settings
    if None) and compare them in each variant MuJoCo's importer accepts."""
    urdf, workdir = Path(urdf), Path(workdir)
    cfg = cfg or ConversionConfig()
    out = FileAgreement(urdf)
    try:
        mujoco_import(urdf, workdir / "default", cfg, default_compiler())
    except ValueError as e:
        out.mujoco_error = _one_line(e)
    try:
        res = convert(urdf, cfg)
        out.warnings = list(res.report["warnings"])
    except URDFConversionError as e:
        out.convert_error = _one_line(e)
        out.empty = "the <robot> has no <link>" in out.convert_error
    if out.mujoco_error is not None or out.convert_error is not None:
        return out
    root = res.report["root_link"]
    for v in variants:
        floating_root = root if v.floating and root != "world" else None
        if v.floating and floating_root is None:
            out.skipped[v.label] = "the root link is 'world': the base is fixed"
            continue
        try:
            ref = mujoco_import(
                urdf,
                workdir / v.label.replace("/", "_"),
                cfg,
                variant_compiler(cfg, v),
                floating_root,
            )
        except ValueError as e:
            out.skipped[v.label] = f"MuJoCo's import refuses it: {_one_line(e)}"
            continue
        if v.floating and cfg.free_joint and v.fuse == cfg.fuse_static:
            ours = res.model  # the default conversion (a free root's pose is set, not compared)
        else:
            vcfg = dataclasses.replace(
                cfg, free_joint=v.floating, fuse_static=v.fuse, root_pos=(0.0, 0.0, 0.0)
            )
            try:
                ours = convert(urdf, vcfg).model
            except URDFConversionError as e:
                a = Agreement(v)
                a.mismatches.append(f"the converter refuses this variant: {_one_line(e)}")
                out.variants.append(a)
                continue
        out.variants.append(compare(ours, ref, v))
    return out
