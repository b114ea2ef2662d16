"""Conversion settings: a frozen dataclass, loadable from a TOML file with sections.

Every field carries its TOML location (section and key) and a one-line description in its
metadata; :func:`load_config` maps the file onto the fields and rejects unknown keys.

TOML layout (every key optional; the values shown are the defaults)::

    model_name = ""            # "" -> the URDF's <robot name>
    robot_file = ""            # "" -> "<model_name>.xml"
    scene_file = "scene.xml"
    mesh_dir = "meshes"
    free_joint = true
    free_joint_name = ""       # "" -> "<root link>_free"
    root_pos = "auto"          # or [x, y, z]
    ground_clearance = 0.0
    keep_visual = true
    balance_inertia = false
    fuse_static = false
    strict = false             # true: refuse what MuJoCo's importer accepts with a warning
    mesh_search_path = []      # more folders to look for mesh files in (relative: to this file)

    [package_dirs]             # package name -> folder, for package:// mesh paths
    my_robot_description = "../description"

    [xacro_args]               # name -> value, for a .xacro input
    prefix = "left_"

    [option]
    timestep = 0.002
    integrator = "implicitfast"
    solver = "Newton"
    iterations = 100
    ls_iterations = 50
    cone = "pyramidal"
    jacobian = "auto"
    gravity = [0.0, 0.0, -9.81]

    [joints]                   # defaults for hinge / slide joints
    armature = 0.0
    damping = 0.0
    frictionloss = 0.0
    [joints.overrides."left_*"]   # joint name or fnmatch glob -> values
    damping = 0.01

    [loops]
    mode = "connect"           # or "hinge"
    tolerance = 1e-5
    hinge_offset = 0.01
    solref = [0.004, 1.0]
    solimp = [0.95, 0.99, 0.001, 0.5, 2.0]

    [contact]
    floor_contact_links = ["*"]
    self_collision = false
    friction = [1.0, 0.005, 0.0001]
    condim = 3
    solref = [0.02, 1.0]
    solimp = [0.9, 0.95, 0.001, 0.5, 2.0]
    [contact.link_friction]    # link name or glob -> friction
    "foot_*" = [1.2, 0.005, 0.0001]

    [actuators.gains]          # actuator name, glob or interface type -> gains
    velocity = { kv = 1.0 }
    position = { kp = 10.0, kv = 0.0 }

    [scene]
    floor_size = [5.0, 5.0, 0.05]
    floor_friction = [1.0, 0.005, 0.0001]
    floor_rgb1 = [0.2, 0.3, 0.4]
    floor_rgb2 = [0.1, 0.2, 0.3]
    light_pos = [0.0, 0.0, 3.0]
    light_dir = [0.0, 0.0, -1.0]
"""

from __future__ import annotations

import dataclasses
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from scorpion_mjx.urdf2mjcf.errors import URDFConversionError

_DEFAULT_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
_DEFAULT_FRICTION = (1.0, 0.005, 0.0001)


def _f(default: Any, section: str, key: str, doc: str, *, factory: bool = False):
    meta = {"section": section, "key": key, "doc": doc}
    if factory:
        return field(default_factory=default, metadata=meta)
    return field(default=default, metadata=meta)


def _default_gains() -> dict[str, dict[str, float]]:
    return {"velocity": {"kv": 1.0}, "position": {"kp": 10.0, "kv": 0.0}}


@dataclass(frozen=True)
class ConversionConfig:
    """Settings for :func:`scorpion_mjx.urdf2mjcf.convert`. Each field documents itself in
    ``dataclasses.fields(ConversionConfig)[i].metadata["doc"]``; see the module docstring for
    the TOML layout."""

    # -- top level ---------------------------------------------------------------------------
    model_name: str = _f(
        "", "", "model_name", "MJCF <mujoco model=...> name; '' = the URDF's robot name."
    )
    robot_file: str = _f("", "", "robot_file", "Robot MJCF file name; '' = model_name + '.xml'.")
    scene_file: str = _f("scene.xml", "", "scene_file", "Scene file (includes the robot file).")
    mesh_dir: str = _f("meshes", "", "mesh_dir", "Mesh folder, relative to the output folder.")
    free_joint: bool = _f(True, "", "free_joint", "Put a free joint on the root link.")
    free_joint_name: str = _f("", "", "free_joint_name", "Free joint name; '' = '<root>_free'.")
    root_pos: Any = _f(
        "auto",
        "",
        "root_pos",
        "Root body position [x, y, z], or 'auto': lowest collision geom at z = "
        "ground_clearance at q = 0 (x = y = 0).",
    )
    ground_clearance: float = _f(0.0, "", "ground_clearance", "Gap under the robot for 'auto'.")
    keep_visual: bool = _f(True, "", "keep_visual", "Keep visual geoms (group 2, no contact).")
    balance_inertia: bool = _f(
        False,
        "",
        "balance_inertia",
        "Accept inertias that violate A + B >= C and let MuJoCo balance them "
        "(compiler balanceinertia); False: such a link is an error.",
    )
    fuse_static: bool = _f(
        False,
        "",
        "fuse_static",
        "Fuse links welded to their parent (fixed joints) into it at compile time (compiler "
        "fusestatic): the same dynamics with fewer bodies and a shallower tree, which MJX "
        "walks level by level.",
    )
    package_dirs: dict = _f(
        dict, "package_dirs", "*", "package name -> folder for package:// URIs.", factory=True
    )
    mesh_search_path: tuple = _f(
        (),
        "",
        "mesh_search_path",
        "Folders searched for a mesh not found where its filename says (relative to the URDF "
        "or package): folder/filename, then folder/<file name alone> (PyBullet's "
        "setAdditionalSearchPath, MuJoCo's meshdir).",
    )
    strict: bool = _f(
        False,
        "",
        "strict",
        "Refuse input that MuJoCo's URDF import accepts with an interpretation (lower > upper, "
        "transmissions that map to no actuator, a mimic on a fixed or unknown joint, a "
        "massless floating root, trailing content after </robot>); False: apply it and warn.",
    )
    xacro_args: dict = _f(
        dict, "xacro_args", "*", "xacro argument name -> value for a .xacro input.", factory=True
    )

    # -- [option] ----------------------------------------------------------------------------
    timestep: float = _f(0.002, "option", "timestep", "Physics timestep in seconds.")
    integrator: str = _f("implicitfast", "option", "integrator", "MuJoCo integrator.")
    solver: str = _f("Newton", "option", "solver", "Constraint solver (PGS, CG, Newton).")
    iterations: int = _f(100, "option", "iterations", "Maximum solver iterations.")
    ls_iterations: int = _f(50, "option", "ls_iterations", "Maximum line-search iterations.")
    cone: str = _f("pyramidal", "option", "cone", "Friction cone (pyramidal or elliptic).")
    jacobian: str = _f("auto", "option", "jacobian", "Constraint Jacobian (dense/sparse/auto).")
    gravity: tuple = _f((0.0, 0.0, -9.81), "option", "gravity", "Gravity vector, m/s^2.")

    # -- [joints] ----------------------------------------------------------------------------
    joint_armature: float = _f(0.0, "joints", "armature", "Default armature of hinge/slide.")
    joint_damping: float = _f(
        0.0, "joints", "damping", "Default damping (URDF <dynamics damping> overrides)."
    )
    joint_frictionloss: float = _f(
        0.0, "joints", "frictionloss", "Default frictionloss (URDF <dynamics friction> overrides)."
    )
    joint_overrides: dict = _f(
        dict,
        "joints",
        "overrides",
        "Joint name or fnmatch glob -> {armature, damping, frictionloss}; beats URDF "
        "<dynamics>; exact names beat globs, later globs (sorted) beat earlier ones.",
        factory=True,
    )

    # -- [loops] -----------------------------------------------------------------------------
    revolute_loop_mode: str = _f(
        "connect",
        "loops",
        "mode",
        "'connect': one connect per revolute loop (planar loops); 'hinge': two connects "
        "offset along the loop axis (also fixes the axis direction).",
    )
    loop_tolerance: float = _f(
        1e-5, "loops", "tolerance", "Max distance (m) between a loop's two frames at q = 0."
    )
    loop_hinge_offset: float = _f(
        0.01, "loops", "hinge_offset", "Offset (m) of the second connect in 'hinge' mode."
    )
    loop_solref: tuple = _f(
        (0.004, 1.0), "loops", "solref", "solref of loop equalities (stiff: 2 x timestep)."
    )
    loop_solimp: tuple = _f(
        (0.95, 0.99, 0.001, 0.5, 2.0), "loops", "solimp", "solimp of loop equalities."
    )

    # -- [contact] ---------------------------------------------------------------------------
    floor_contact_links: tuple = _f(
        ("*",),
        "contact",
        "floor_contact_links",
        "Links (names or globs) whose collision geoms may touch the floor; all other "
        "collision geoms never collide.",
    )
    self_collision: bool = _f(
        False,
        "contact",
        "self_collision",
        "False: robot geoms collide only with the floor (contype 0, conaffinity 1). True: "
        "allowed geoms also collide with each other (contype 1, conaffinity 1).",
    )
    geom_friction: tuple = _f(_DEFAULT_FRICTION, "contact", "friction", "Geom friction.")
    geom_condim: int = _f(3, "contact", "condim", "Contact dimensionality of robot geoms.")
    geom_solref: tuple = _f((0.02, 1.0), "contact", "solref", "Contact solref of robot geoms.")
    geom_solimp: tuple = _f(_DEFAULT_SOLIMP, "contact", "solimp", "Contact solimp of geoms.")
    link_friction: dict = _f(
        dict,
        "contact",
        "link_friction",
        "Link name or glob -> friction (1-3 numbers).",
        factory=True,
    )

    # -- [actuators] -------------------------------------------------------------------------
    actuator_gains: dict = _f(
        _default_gains,
        "actuators",
        "gains",
        "Actuator name, glob or interface type ('velocity', 'position') -> gains "
        "(velocity: kv; position: kp, kv). Merged type < glob < exact name.",
        factory=True,
    )

    # -- [scene] -----------------------------------------------------------------------------
    floor_size: tuple = _f((5.0, 5.0, 0.05), "scene", "floor_size", "Floor plane size.")
    floor_friction: tuple = _f(_DEFAULT_FRICTION, "scene", "floor_friction", "Floor friction.")
    floor_rgb1: tuple = _f((0.2, 0.3, 0.4), "scene", "floor_rgb1", "Checker colour 1.")
    floor_rgb2: tuple = _f((0.1, 0.2, 0.3), "scene", "floor_rgb2", "Checker colour 2.")
    light_pos: tuple = _f((0.0, 0.0, 3.0), "scene", "light_pos", "Directional light position.")
    light_dir: tuple = _f((0.0, 0.0, -1.0), "scene", "light_dir", "Directional light direction.")

    def __post_init__(self) -> None:
        validate_config(self)

    @property
    def robot_filename(self) -> str:
        """The robot MJCF file name: ``robot_file`` or ``model_name + '.xml'``."""
        return self.robot_file or f"{self.model_name or 'robot'}.xml"

    def free_joint_name_for(self, root_link: str) -> str:
        """The free joint's name: ``free_joint_name`` or ``'<root_link>_free'``."""
        return self.free_joint_name or f"{root_link}_free"


_VECTORS = {
    "gravity": 3,
    "loop_solref": 2,
    "loop_solimp": 5,
    "geom_friction": 3,
    "geom_solref": 2,
    "geom_solimp": 5,
    "floor_size": 3,
    "floor_friction": 3,
    "floor_rgb1": 3,
    "floor_rgb2": 3,
    "light_pos": 3,
    "light_dir": 3,
}
_CHOICES = {
    "integrator": ("Euler", "RK4", "implicit", "implicitfast"),
    "solver": ("PGS", "CG", "Newton"),
    "cone": ("pyramidal", "elliptic"),
    "jacobian": ("dense", "sparse", "auto"),
    "revolute_loop_mode": ("connect", "hinge"),
}
_JOINT_KEYS = ("armature", "damping", "frictionloss")
_GAIN_KEYS = ("kp", "kv")


def _num(x: Any, where: str) -> float:
    if isinstance(x, bool) or not isinstance(x, int | float):
        raise URDFConversionError(f"config: {where} must be a number, got {x!r}")
    return float(x)


def _vec(x: Any, n: int | None, where: str) -> tuple[float, ...]:
    if not isinstance(x, list | tuple):
        raise URDFConversionError(f"config: {where} must be a list of numbers, got {x!r}")
    if n is not None and len(x) != n:
        raise URDFConversionError(f"config: {where} must have {n} numbers, got {len(x)}")
    return tuple(_num(v, where) for v in x)


def validate_config(cfg: ConversionConfig) -> None:
    """Check types and choices; normalises lists to tuples (bypassing frozen)."""

    def put(name: str, value: Any) -> None:
        object.__setattr__(cfg, name, value)

    for name, n in _VECTORS.items():
        put(name, _vec(getattr(cfg, name), n, name))
    for name, choices in _CHOICES.items():
        if getattr(cfg, name) not in choices:
            raise URDFConversionError(
                f"config: {name} = {getattr(cfg, name)!r}; expected one of {', '.join(choices)}"
            )
    if isinstance(cfg.root_pos, str):
        if cfg.root_pos != "auto":
            raise URDFConversionError("config: root_pos must be 'auto' or [x, y, z]")
    else:
        put("root_pos", _vec(cfg.root_pos, 3, "root_pos"))
    for name in ("timestep", "loop_tolerance", "loop_hinge_offset"):
        if _num(getattr(cfg, name), name) <= 0:
            raise URDFConversionError(f"config: {name} must be positive")
    for name in ("ground_clearance", "joint_armature", "joint_damping", "joint_frictionloss"):
        put(name, _num(getattr(cfg, name), name))
    for name in ("iterations", "ls_iterations", "geom_condim"):
        v = getattr(cfg, name)
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise URDFConversionError(f"config: {name} must be a positive integer, got {v!r}")
    if cfg.geom_condim not in (1, 3, 4, 6):
        raise URDFConversionError("config: contact.condim must be 1, 3, 4 or 6")
    links = cfg.floor_contact_links
    if isinstance(links, str) or not all(isinstance(s, str) for s in links):
        raise URDFConversionError("config: floor_contact_links must be a list of strings")
    put("floor_contact_links", tuple(links))
    for pat, vals in cfg.joint_overrides.items():
        if not isinstance(vals, dict):
            raise URDFConversionError(f"config: joints.overrides.{pat} must be a table")
        for k, v in vals.items():
            if k not in _JOINT_KEYS:
                raise URDFConversionError(f"config: unknown key joints.overrides.{pat}.{k}")
            _num(v, f"joints.overrides.{pat}.{k}")
    for pat, vals in cfg.actuator_gains.items():
        if not isinstance(vals, dict):
            raise URDFConversionError(f"config: actuators.gains.{pat} must be a table")
        for k, v in vals.items():
            if k not in _GAIN_KEYS:
                raise URDFConversionError(f"config: unknown key actuators.gains.{pat}.{k}")
            _num(v, f"actuators.gains.{pat}.{k}")
    fr = {}
    for pat, v in cfg.link_friction.items():
        v = [v] if isinstance(v, int | float) else v
        vec = _vec(v, None, f"contact.link_friction.{pat}")
        if not 1 <= len(vec) <= 3:
            raise URDFConversionError(f"config: contact.link_friction.{pat}: 1 to 3 numbers")
        fr[pat] = vec + _DEFAULT_FRICTION[len(vec) :]
    put("link_friction", fr)
    for pkg, d in cfg.package_dirs.items():
        if not isinstance(d, str):
            raise URDFConversionError(f"config: package_dirs.{pkg} must be a path string")
    dirs = cfg.mesh_search_path
    if isinstance(dirs, str) or not all(isinstance(d, str) for d in dirs):
        raise URDFConversionError("config: mesh_search_path must be a list of folder strings")
    put("mesh_search_path", tuple(dirs))
    if not isinstance(cfg.strict, bool):
        raise URDFConversionError(f"config: strict must be true or false, got {cfg.strict!r}")
    for k, v in cfg.xacro_args.items():
        if not isinstance(v, str):
            raise URDFConversionError(f"config: xacro_args.{k} must be a string, got {v!r}")


def _field_table() -> dict[tuple[str, str], dataclasses.Field]:
    return {
        (f.metadata["section"], f.metadata["key"]): f for f in dataclasses.fields(ConversionConfig)
    }


def config_from_dict(data: dict[str, Any], base_dir: str | Path | None = None) -> ConversionConfig:
    """Build a config from a TOML-shaped dict (sections as nested tables)."""
    table = _field_table()
    sections = {sec for sec, _ in table if sec}
    kwargs: dict[str, Any] = {}
    for key, value in data.items():
        if key == "package_dirs":
            if not isinstance(value, dict):
                raise URDFConversionError("config: [package_dirs] must be a table")
            dirs = {}
            for pkg, d in value.items():
                if not isinstance(d, str):
                    raise URDFConversionError(f"config: package_dirs.{pkg} must be a string")
                p = Path(d)
                if base_dir is not None and not p.is_absolute():
                    p = Path(base_dir) / p
                dirs[pkg] = str(p)
            kwargs["package_dirs"] = dirs
        elif key == "xacro_args":
            if not isinstance(value, dict):
                raise URDFConversionError("config: [xacro_args] must be a table")
            kwargs["xacro_args"] = dict(value)
        elif key == "mesh_search_path":
            if isinstance(value, str) or not isinstance(value, list):
                raise URDFConversionError("config: mesh_search_path must be a list of folders")
            paths = []
            for d in value:
                if not isinstance(d, str):
                    raise URDFConversionError("config: mesh_search_path entries must be strings")
                p = Path(d)
                if base_dir is not None and not p.is_absolute():
                    p = Path(base_dir) / p
                paths.append(str(p))
            kwargs["mesh_search_path"] = tuple(paths)
        elif key in sections and isinstance(value, dict):
            for sub, v in value.items():
                f = table.get((key, sub))
                if f is None:
                    raise URDFConversionError(f"config: unknown key '{key}.{sub}'")
                kwargs[f.name] = v
        elif ("", key) in table:
            kwargs[table[("", key)].name] = value
        else:
            raise URDFConversionError(f"config: unknown key '{key}'")
    return ConversionConfig(**kwargs)


def load_config(path: str | Path) -> ConversionConfig:
    """Read a TOML config file. Unknown keys raise :class:`URDFConversionError` naming them;
    relative ``package_dirs`` and ``mesh_search_path`` entries are taken relative to the config
    file's folder."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise URDFConversionError(f"config file not found: {path}") from None
    except tomllib.TOMLDecodeError as e:
        raise URDFConversionError(f"config file {path}: invalid TOML: {e}") from None
    return config_from_dict(data, base_dir=path.parent)


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, tuple | list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return (
            "{}"
            if not v
            else "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
        )
    return repr(v)


def config_table() -> str:
    """Every config key as a markdown table (TOML key, default, meaning), from the fields'
    metadata: the reference table of docs/converter.md (a test keeps the two equal)."""
    lines = ["| TOML key | default | meaning |", "|---|---|---|"]
    for f in dataclasses.fields(ConversionConfig):
        sec, key = f.metadata["section"], f.metadata["key"]
        name = key if not sec else (f"[{sec}]" if key == "*" else f"{sec}.{key}")
        default = f.default_factory() if f.default is dataclasses.MISSING else f.default
        doc = f.metadata["doc"].replace("|", "\\|").replace("<", "&lt;")
        lines.append(f"| `{name}` | `{_toml_value(default)}` | {doc} |")
    return "\n".join(lines) + "\n"
