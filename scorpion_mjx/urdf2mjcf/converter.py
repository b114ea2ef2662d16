"""``convert()``: URDF -> MJCF robot + scene text and mesh assets; ``write_mjcf()``.

Pipeline: parse + validate (:mod:`parsing`) -> bodies, geoms, inertials (:mod:`model`) ->
loop sites -> compile the tree with MuJoCo and run forward kinematics at q = 0 (root height
for ``root_pos = "auto"``, loop frame check, hinge-mode sites) -> equalities, exclusions,
actuators, keyframe (:mod:`loops`, :mod:`actuators`) -> text (:mod:`writer`) -> compile again
to validate and report.
"""

from __future__ import annotations

import contextlib
import dataclasses
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from scorpion_mjx.urdf2mjcf.actuators import build_actuators
from scorpion_mjx.urdf2mjcf.config import ConversionConfig
from scorpion_mjx.urdf2mjcf.errors import Issues, URDFConversionError
from scorpion_mjx.urdf2mjcf.loops import add_loop_sites, check_and_close, loop_exclusions
from scorpion_mjx.urdf2mjcf.mjx_check import check as mjx_check
from scorpion_mjx.urdf2mjcf.mjx_check import collision_pairs
from scorpion_mjx.urdf2mjcf.model import RobotSpec, build_robot
from scorpion_mjx.urdf2mjcf.parsing import parse_urdf
from scorpion_mjx.urdf2mjcf.spatial import fmtv
from scorpion_mjx.urdf2mjcf.writer import RobotWriter, header, scene_xml
from scorpion_mjx.urdf2mjcf.xacro_input import is_xacro, run_xacro

COLLISION_GROUP = 3


@dataclass(frozen=True)
class ConversionResult:
    """The converted model. ``assets`` maps mesh file names (relative to ``cfg.mesh_dir``) to
    their bytes; ``report`` summarises the compiled model (see :func:`convert`)."""

    robot_xml: str
    scene_xml: str
    assets: dict[str, bytes]
    report: dict
    config: ConversionConfig = field(repr=False)
    model: mujoco.MjModel | None = field(default=None, repr=False, compare=False)  # the scene

    @property
    def robot_file(self) -> str:
        return self.config.robot_filename

    @property
    def scene_file(self) -> str:
        return self.config.scene_file

    def files(self) -> dict[str, bytes]:
        """Relative output path -> bytes, for every file :func:`write_mjcf` writes."""
        out = {
            self.robot_file: self.robot_xml.encode(),
            self.scene_file: self.scene_xml.encode(),
        }
        for name, data in sorted(self.assets.items()):
            out[f"{self.config.mesh_dir}/{name}"] = data
        return out

    def compile(self, scene: bool = True) -> mujoco.MjModel:
        """Compile the scene (or the robot alone) from memory."""
        return _compile(
            self.scene_xml if scene else self.robot_xml,
            self.config,
            self.assets,
            include=self.robot_xml if scene else None,
        )


@contextlib.contextmanager
def mujoco_warnings() -> Iterator[list[str]]:
    """Collect the warnings MuJoCo's compiler emits (instead of printing them) in a list."""
    got: list[str] = []
    prev = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(got.append)
    try:
        yield got
    finally:
        mujoco.set_mju_user_warning(prev)


def _vfs(cfg: ConversionConfig, assets: dict[str, bytes], include: str | None) -> dict:
    vfs = {f"{cfg.mesh_dir}/{k}": v for k, v in assets.items()}
    if include is not None:
        vfs[cfg.robot_filename] = include.encode()
    return vfs


def _compile(
    xml: str, cfg: ConversionConfig, assets: dict[str, bytes], include: str | None = None
) -> mujoco.MjModel:
    try:
        return mujoco.MjModel.from_xml_string(xml, _vfs(cfg, assets, include))
    except ValueError as e:
        msg = " ".join(str(e).split())
        raise URDFConversionError(f"MuJoCo rejected the converted model: {msg}") from None


def _failing_mesh(e: URDFConversionError, robot: RobotSpec, cfg, assets: dict):
    """The mesh asset a MuJoCo error is about: named as the element, its file quoted, or else
    the first mesh that fails to compile on its own (MuJoCo's message does not always say)."""
    hit = re.search(r"Element name '([^']+)'", str(e))
    for m in robot.meshes.meshes:
        if hit and m.name == hit.group(1):
            return m
    for m in robot.meshes.meshes:
        if f"/{m.file}'" in str(e) or f"'{m.file}'" in str(e):
            return m
    if hit:  # an element that is not a mesh: not a mesh error
        return None
    for m in robot.meshes.meshes:
        scale = "" if m.scale == (1.0, 1.0, 1.0) else f' scale="{fmtv(m.scale)}"'
        shell = ' inertia="shell"' if m.shell else ""
        xml = (
            f'<mujoco><compiler meshdir="{cfg.mesh_dir}"/><asset><mesh name="m" '
            f'file="{m.file}"{scale}{shell}/></asset><worldbody><geom type="mesh" mesh="m"/>'
            "</worldbody></mujoco>"
        )
        try:
            _compile(xml, cfg, assets)
        except URDFConversionError:
            return m
    return None


def _reason(e: URDFConversionError) -> str:
    """MuJoCo's message without our prefix, its 'Error: ' and the generated element's name."""
    reason = str(e).removeprefix("MuJoCo rejected the converted model: ")
    return re.sub(r"\s*Element name '[^']+', id \d+.*$", "", reason).removeprefix("Error: ")


def _mesh_error(e: URDFConversionError, robot: RobotSpec, mesh) -> URDFConversionError:
    """MuJoCo's error about a mesh asset -> the same error naming the URDF element(s) that use
    the mesh file, so that the message points into the URDF, not into the generated MJCF."""
    users = robot.meshes.users.get(mesh.name, [])
    where = users[0] if users else f"mesh '{mesh.file}'"
    more = f" (and {len(users) - 1} more)" if len(users) > 1 else ""
    src = robot.meshes.sources.get(mesh.file)
    name = src.name if src is not None else mesh.file
    return URDFConversionError(f"{where}{more}: MuJoCo cannot use mesh '{name}': {_reason(e)}")


def _compile_tree(
    writer: RobotWriter, robot: RobotSpec, cfg, assets: dict, issues: Issues
) -> mujoco.MjModel:
    """Compile the tree (root at the origin). Meshes MuJoCo finds too flat for a volume
    (open or planar visual meshes) are switched to inertia="shell", an OBJ MuJoCo's decoder
    refuses is converted to STL (trimesh), and the compile retried; any other mesh error is
    reported against the URDF element that uses the mesh."""
    reencoded: set[str] = set()
    while True:
        try:
            return _compile(writer.robot_xml(root_pos=(0.0, 0.0, 0.0)), cfg, assets)
        except URDFConversionError as e:
            mesh = _failing_mesh(e, robot, cfg, assets)
            if mesh is None:
                raise
            if "mesh volume is too small" in str(e) and not mesh.shell:
                mesh.shell = True
                continue
            where = (robot.meshes.users.get(mesh.name) or [f"mesh '{mesh.file}'"])[0]
            old = mesh.file
            if old not in reencoded and robot.meshes.reencode(mesh, where):
                reencoded.add(mesh.file)
                assets.clear()
                assets.update(robot.meshes.files)
                issues.warn(
                    f"{where}: MuJoCo's OBJ reader refuses '{old}' ({_reason(e)[:120]}); "
                    "converted to STL"
                )
                continue
            raise _mesh_error(e, robot, mesh) from None


def lowest_collision_z(m: mujoco.MjModel, d: mujoco.MjData) -> float | None:
    """Lowest world z of any collision geom (group 3) after mj_kinematics."""
    zmin = None
    T = mujoco.mjtGeom
    for i in range(m.ngeom):
        if m.geom_group[i] != COLLISION_GROUP:
            continue
        t = m.geom_type[i]
        s = m.geom_size[i]
        R = d.geom_xmat[i].reshape(3, 3)
        z0 = d.geom_xpos[i][2]
        rz = np.abs(R[2])
        if t == T.mjGEOM_SPHERE:
            z = z0 - s[0]
        elif t == T.mjGEOM_CAPSULE:
            z = z0 - rz[2] * s[1] - s[0]
        elif t == T.mjGEOM_CYLINDER:
            z = z0 - rz[2] * s[1] - s[0] * np.sqrt(max(0.0, 1 - R[2, 2] ** 2))
        elif t == T.mjGEOM_BOX:
            z = z0 - float(rz @ s[:3])
        elif t == T.mjGEOM_ELLIPSOID:
            z = z0 - float(np.sqrt(np.sum((R[2] * s[:3]) ** 2)))
        elif t == T.mjGEOM_MESH:
            mid = m.geom_dataid[i]
            a, n = m.mesh_vertadr[mid], m.mesh_vertnum[mid]
            v = m.mesh_vert[a : a + n]
            z = z0 + float(np.min(v @ R[2]))
        else:
            continue
        zmin = z if zmin is None else min(zmin, float(z))
    return zmin


def convert(urdf_path: str | Path, cfg: ConversionConfig | None = None) -> ConversionResult:
    """Convert a URDF (tree + ``<loop_joint>`` + ``<transmission>`` + ``<mimic>``) to MJCF.
    A ``*.xacro`` file is expanded first (``cfg.xacro_args``; needs the ``xacro`` package).

    ``report`` keys: urdf, model_name, root_link, nlinks, nbody (MuJoCo's, world included),
    njnt, nq, nv, ngeom, nsite, nmesh, nloops, neq, nexclude, nactuators, total_mass, root_pos,
    free_joint (its name, or None for a fixed base), actuators (name -> type), loops (name ->
    gap at q = 0 in m), skipped_geoms, warnings (every interpretation the converter applied;
    with ``cfg.strict`` those marked lenient are errors instead), mjx (what MJX-JAX or MuJoCo
    Warp would refuse or run slowly in the scene, :mod:`mjx_check`).
    """
    cfg = cfg or ConversionConfig()
    urdf_path = Path(urdf_path)
    issues = Issues(strict=cfg.strict)
    data = None
    if is_xacro(urdf_path):
        data = run_xacro(urdf_path, cfg.xacro_args, cfg.package_dirs)
    urdf = parse_urdf(urdf_path, issues, data)
    if not cfg.model_name:
        cfg = dataclasses.replace(cfg, model_name=urdf.name)
    robot = build_robot(urdf, cfg, issues)
    add_loop_sites(robot)
    actuators = build_actuators(urdf, cfg, robot, issues)
    writer = RobotWriter(cfg, robot)
    assets = dict(robot.meshes.files)
    with mujoco_warnings() as compiler_warnings:
        res = _convert(urdf, urdf_path, cfg, robot, actuators, writer, assets, issues)
    for w in dict.fromkeys(compiler_warnings):
        issues.warn(f"MuJoCo's compiler: {' '.join(w.split())}")
    res.report["warnings"] = list(issues.warnings)
    return res


def _convert(urdf, urdf_path, cfg, robot, actuators, writer, assets, issues) -> ConversionResult:
    """The compile steps of :func:`convert`, from the built robot to the result."""

    # 1) the tree alone, root at the origin: forward kinematics at q = 0
    m0 = _compile_tree(writer, robot, cfg, assets, issues)
    d0 = mujoco.MjData(m0)
    mujoco.mj_kinematics(m0, d0)
    if cfg.root_pos == "auto":
        z = lowest_collision_z(m0, d0)
        root_pos = (0.0, 0.0, cfg.ground_clearance - (z if z is not None else 0.0))
    else:
        root_pos = tuple(cfg.root_pos)
    gaps = {}
    for lp in urdf.loops:
        ia = mujoco.mj_name2id(m0, mujoco.mjtObj.mjOBJ_SITE, f"{lp.name}_a")
        ib = mujoco.mj_name2id(m0, mujoco.mjtObj.mjOBJ_SITE, f"{lp.name}_b")
        gaps[lp.name] = float(np.linalg.norm(d0.site_xpos[ia] - d0.site_xpos[ib]))
    equalities = check_and_close(robot, cfg, m0, d0)
    excludes = loop_exclusions(robot)

    # 2) final text, compiled as a check and for the report
    parts = dict(
        root_pos=root_pos,
        equalities=equalities,
        mimics=urdf.mimics,
        excludes=excludes,
        actuators=actuators,
    )
    # the home keyframe is qpos0: the tree's, with the free root moved to root_pos (equalities
    # and actuators do not change qpos0, so no compile of them is needed for it)
    keyframe = [float(x) for x in m0.qpos0]
    if robot.free_joint is not None:
        keyframe[0:3] = [float(x) for x in root_pos]
    name = urdf_path.name
    robot_xml = writer.robot_xml(
        **parts, keyframe=keyframe, header_text=header(name, f"robot model '{cfg.model_name}'")
    )
    scene = scene_xml(cfg, header(name, f"scene (floor, light) including {cfg.robot_filename}"))
    m = _compile(scene, cfg, assets, include=robot_xml)
    report = {
        "urdf": name,
        "model_name": cfg.model_name,
        "root_link": urdf.root,
        "nlinks": len(urdf.links),
        "nbody": int(m.nbody),
        "njnt": int(m.njnt),
        "nq": int(m.nq),
        "nv": int(m.nv),
        "ngeom": int(m.ngeom),
        "nsite": int(m.nsite),
        "nmesh": int(m.nmesh),
        "nloops": len(urdf.loops),
        "neq": int(m.neq),
        "nexclude": int(m.nexclude),
        "nactuators": int(m.nu),
        "total_mass": float(np.sum(m.body_mass)),
        "root_pos": [float(x) for x in root_pos],
        "free_joint": robot.free_joint.name if robot.free_joint is not None else None,
        "actuators": {a.name: a.tag for a in actuators},
        "loops": gaps,
        "skipped_geoms": list(robot.skipped_geoms),
        "warnings": list(issues.warnings),
        "mjx": [f.line() for f in mjx_check(m)],
        "collision_pairs": len(collision_pairs(m)),
    }
    return ConversionResult(robot_xml, scene, assets, report, cfg, m)


def write_mjcf(res: ConversionResult, out_dir: str | Path) -> list[Path]:
    """Write the robot file, scene.xml and meshes (under ``out_dir/<mesh_dir>``); returns the
    written paths."""
    out_dir = Path(out_dir)
    written = []
    for rel, data in res.files().items():
        p = out_dir / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(data)
        written.append(p)
    return written
