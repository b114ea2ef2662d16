"""Read and validate a URDF: the link/joint tree (via yourdfpy), plus the elements yourdfpy
does not keep (``<loop_joint>``, ``<transmission>``, inertials, mimic details) read with lxml.

Everything is validated here, before yourdfpy sees the file, so that malformed input gives one
specific :class:`URDFConversionError` naming the element instead of an obscure parser error.
"""

from __future__ import annotations

import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yourdfpy
from lxml import etree

from scorpion_mjx.urdf2mjcf.errors import Issues, URDFConversionError

#: URDF joint types, plus PyBullet's ``spherical`` (a MuJoCo ball joint, as MuJoCo's import).
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar", "spherical")
#: Types a <mimic> can sit on or target: MuJoCo's joint equality couples two 1-dof joints.
MIMIC_TYPES = ("revolute", "continuous", "prismatic")
#: Attributes read as numbers: commas in them are separators (PyBullet reads "0.07, 0, 1").
NUMERIC_ATTRS = (
    "xyz",
    "rpy",
    "size",
    "scale",
    "rgba",
    "radius",
    "length",
    "value",
    "ixx",
    "ixy",
    "ixz",
    "iyy",
    "iyz",
    "izz",
    "lower",
    "upper",
    "effort",
    "velocity",
    "damping",
    "friction",
    "multiplier",
    "offset",
)
LOOP_TYPES = ("revolute", "continuous", "ball", "spherical", "fixed")
#: URDF shapes, plus ``capsule`` (not in the URDF spec; MuJoCo's and PyBullet's readers take it).
GEOMETRY_TAGS = ("box", "cylinder", "sphere", "capsule", "mesh")


@dataclass
class Inertial:
    """A link's inertial, exactly as in the URDF (tensor in the inertial origin's frame)."""

    mass: float
    xyz: np.ndarray
    rpy: np.ndarray
    inertia: np.ndarray  # 3x3, symmetric


@dataclass
class LoopSpec:
    """One ``<loop_joint>``: two frames (on link1 and link2) that coincide at q = 0."""

    name: str
    type: str
    link1: str
    xyz1: np.ndarray
    rpy1: np.ndarray
    link2: str
    xyz2: np.ndarray
    rpy2: np.ndarray
    axis: np.ndarray  # unit vector in link1's loop frame


@dataclass
class TransmissionSpec:
    """One single-joint ROS transmission -> one MuJoCo actuator."""

    name: str  # the <transmission name>
    actuator: str  # the <actuator name> (the MuJoCo actuator's name)
    joint: str
    interface: str  # "velocity", "position" or "effort"
    reduction: float


@dataclass
class MimicSpec:
    """``<mimic joint multiplier offset>``: q_joint = offset + multiplier * q_target."""

    joint: str
    target: str
    multiplier: float
    offset: float


@dataclass
class ParsedURDF:
    """A validated URDF: yourdfpy objects for links / joints plus what yourdfpy does not keep."""

    path: Path
    name: str
    robot: yourdfpy.Robot
    links: dict[str, yourdfpy.Link]
    joints: dict[str, yourdfpy.Joint]
    parent_joint: dict[str, yourdfpy.Joint]  # child link -> joint
    child_joints: dict[str, list[yourdfpy.Joint]]  # parent link -> joints in document order
    root: str
    inertials: dict[str, Inertial]  # links without <inertial> are absent
    capsules: set[tuple[str, str, int]]  # (link, "visual"/"collision", index): a <capsule>
    materials: dict[str, tuple[float, ...]]  # global named materials with a colour
    loops: list[LoopSpec] = field(default_factory=list)
    transmissions: list[TransmissionSpec] = field(default_factory=list)
    mimics: list[MimicSpec] = field(default_factory=list)

    @property
    def directory(self) -> Path:
        return self.path.parent

    def ancestors(self, link: str) -> list[str]:
        """``[link, parent, ..., root]``."""
        out = [link]
        while out[-1] in self.parent_joint:
            out.append(self.parent_joint[out[-1]].parent)
        return out

    def dfs_links(self) -> list[str]:
        """Links in depth-first order, children in document order (the MJCF body order)."""
        order: list[str] = []
        stack = [self.root]
        while stack:
            link = stack.pop()
            order.append(link)
            stack.extend(j.child for j in reversed(self.child_joints.get(link, [])))
        return order


# --------------------------------------------------------------------------------------------
# small validated readers


def floats(el, attr: str, n: int | tuple[int, ...] | None, where: str, default=None):
    """Parse a whitespace-separated list of finite floats from attribute ``attr``."""
    s = el.get(attr) if el is not None else None
    if s is None:
        if default is None:
            raise URDFConversionError(f"{where} is missing the '{attr}' attribute")
        return np.array(default, dtype=float)
    try:
        vals = [float(p) for p in s.replace(",", " ").split()]
    except ValueError:
        raise URDFConversionError(f"{where}: {attr}={s!r} is not a list of numbers") from None
    counts = (n,) if isinstance(n, int) else n
    if counts is not None and len(vals) not in counts:
        want = " or ".join(str(c) for c in counts)
        raise URDFConversionError(f"{where}: {attr}={s!r} must have {want} numbers")
    if not all(math.isfinite(v) for v in vals):
        raise URDFConversionError(f"{where}: {attr}={s!r} is not finite")
    return np.array(vals, dtype=float)


def scalar(el, attr: str, where: str, default: float | None = None) -> float | None:
    if el is None or el.get(attr) is None:
        return default
    return float(floats(el, attr, 1, where)[0])


def _origin(el, where: str) -> tuple[np.ndarray, np.ndarray]:
    o = el.find("origin") if el is not None else None
    if o is None:
        return np.zeros(3), np.zeros(3)
    w = f"{where} <origin>"
    return floats(o, "xyz", 3, w, (0, 0, 0)), floats(o, "rpy", 3, w, (0, 0, 0))


#: Children that may appear at most once (MuJoCo's reader refuses a repeated one: "repeated
#: element"; yourdfpy would silently take the first).
SINGLE_CHILDREN = {
    "joint": ("parent", "child", "origin", "axis", "limit", "dynamics", "mimic"),
    "inertial": ("origin", "mass", "inertia"),
    "visual": ("origin", "geometry", "material"),
    "collision": ("origin", "geometry"),
}


def _single_children(el, where: str) -> None:
    for tag in SINGLE_CHILDREN.get(el.tag, ()):
        n = len(el.findall(tag))
        if n > 1:
            raise URDFConversionError(
                f"{where} has {n} <{tag}> elements; at most one is allowed (MuJoCo refuses the "
                "file too)"
            )


def _text(el) -> str:
    return (el.text or "").strip() if el is not None else ""


# --------------------------------------------------------------------------------------------


def _parse_bytes(data: bytes) -> etree._Element:
    parser = etree.XMLParser(remove_blank_text=True, remove_comments=True)
    try:
        return etree.parse(io.BytesIO(data), parser).getroot()
    except etree.XMLSyntaxError:
        # some URDFs declare <?xml version="0.0"?> (or put blank lines before the
        # declaration), which lxml refuses but other URDF readers accept: retry once without it
        stripped = re.sub(rb"^\s*<\?xml[^>]*\?>", b"", data, count=1)
        if stripped == data:
            raise
        return etree.parse(io.BytesIO(stripped), parser).getroot()


def _read_xml(path: Path, issues: Issues, data: bytes | None = None) -> etree._Element:
    if data is None:
        if not path.is_file():
            raise URDFConversionError(f"URDF file not found: {path}")
        data = path.read_bytes()
    try:
        root = _parse_bytes(data)
    except etree.XMLSyntaxError as e:
        # content after </robot> (a NUL byte, a second element, stray text): MuJoCo's reader
        # stops at the end of the first element; so does this one, with a warning
        end = data.find(b"</robot>")
        tail = data[end + len(b"</robot>") :] if end >= 0 else b""
        root = None
        if tail.strip():
            try:
                root = _parse_bytes(data[: end + len(b"</robot>")])
            except etree.XMLSyntaxError:
                root = None
        if root is None:
            raise URDFConversionError(f"cannot parse URDF XML {path}: {e}") from None
        line = data[:end].count(b"\n") + 1
        shown = tail.strip()[:40].decode(errors="replace")
        issues.lenient(f"{path.name}: content after </robot> (line {line}): {shown!r}", "ignored")
    if root.tag != "robot":
        raise URDFConversionError(f"{path}: root element is <{root.tag}>, expected <robot>")
    return root


def _check_geometry(el, where: str) -> None:
    _single_children(el, where)
    g = el.find("geometry")
    if g is None or len(g) == 0:
        raise URDFConversionError(f"{where} has no <geometry>")
    shape = g[0]
    w = f"{where} <geometry><{shape.tag}>"
    if shape.tag == "box":
        floats(shape, "size", 3, w)
    elif shape.tag in ("cylinder", "capsule"):
        floats(shape, "radius", 1, w)
        floats(shape, "length", 1, w)
    elif shape.tag == "sphere":
        floats(shape, "radius", 1, w)
    elif shape.tag == "mesh":
        if not shape.get("filename"):
            raise URDFConversionError(f"{w} is missing the 'filename' attribute")
        scale = floats(shape, "scale", (1, 3), w, (1, 1, 1))
        if np.any(scale == 0):
            raise URDFConversionError(
                f"{w}: scale={shape.get('scale')!r} has a zero component (the mesh would have "
                "no volume; MuJoCo refuses it)"
            )
    else:
        raise URDFConversionError(f"{where}: unsupported geometry <{shape.tag}>")
    _origin(el, where)


def _check_material(m, where: str) -> None:
    c = m.find("color")
    if c is not None:
        floats(c, "rgba", 4, f"{where} <color>", (1, 1, 1, 1))


def _read_inertial(link_el, where: str) -> Inertial | None:
    els = link_el.findall("inertial")
    if len(els) > 1:
        raise URDFConversionError(
            f"{where} has {len(els)} <inertial> elements; a link has at most one (MuJoCo "
            "refuses the file too)"
        )
    el = els[0] if els else None
    if el is None:
        return None
    w = f"{where} <inertial>"
    _single_children(el, w)
    xyz, rpy = _origin(el, w)
    mass_el = el.find("mass")
    mass = scalar(mass_el, "value", f"{w} <mass>", 0.0) if mass_el is not None else 0.0
    ie = el.find("inertia")
    vals = {}
    for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
        vals[k] = scalar(ie, k, f"{w} <inertia>", 0.0) if ie is not None else 0.0
    inertia = np.array(
        [
            [vals["ixx"], vals["ixy"], vals["ixz"]],
            [vals["ixy"], vals["iyy"], vals["iyz"]],
            [vals["ixz"], vals["iyz"], vals["izz"]],
        ]
    )
    return Inertial(mass=float(mass), xyz=xyz, rpy=rpy, inertia=inertia)


def _check_joint(j, name: str, links: set[str]) -> tuple[str, str]:
    w = f"joint '{name}'"
    _single_children(j, w)
    jtype = j.get("type")
    if jtype is None:
        raise URDFConversionError(f"{w} is missing the 'type' attribute")
    if jtype not in JOINT_TYPES:
        raise URDFConversionError(
            f"{w} has unknown type '{jtype}' (expected one of {', '.join(JOINT_TYPES)})"
        )
    ends = []
    for tag in ("parent", "child"):
        e = j.find(tag)
        if e is None or not e.get("link"):
            raise URDFConversionError(f"{w} is missing <{tag} link=...>")
        if e.get("link") not in links:
            raise URDFConversionError(f"{w} refers to unknown {tag} link '{e.get('link')}'")
        ends.append(e.get("link"))
    if ends[0] == ends[1]:
        raise URDFConversionError(f"{w} connects link '{ends[0]}' to itself")
    _origin(j, w)
    ax = j.find("axis")
    if ax is not None:
        a = floats(ax, "xyz", 3, f"{w} <axis>", (1, 0, 0))
        if jtype in ("revolute", "continuous", "prismatic") and np.linalg.norm(a) < 1e-12:
            raise URDFConversionError(f"{w} has a zero <axis>")
    lim = j.find("limit")
    if lim is not None:
        for k in ("lower", "upper", "effort", "velocity"):
            scalar(lim, k, f"{w} <limit>")
    dyn = j.find("dynamics")
    if dyn is not None:
        for k in ("damping", "friction"):
            scalar(dyn, k, f"{w} <dynamics>")
    return ends[0], ends[1]


def _read_loops(root, links: set[str], joint_names: set[str]) -> list[LoopSpec]:
    loops: list[LoopSpec] = []
    seen: set[str] = set()
    for el in root.findall("loop_joint"):
        name = el.get("name")
        if not name:
            raise URDFConversionError("a <loop_joint> is missing the 'name' attribute")
        w = f"loop_joint '{name}'"
        if name in seen:
            raise URDFConversionError(f"duplicate loop_joint name '{name}'")
        seen.add(name)
        ltype = el.get("type")
        if ltype is None:
            raise URDFConversionError(f"{w} is missing the 'type' attribute")
        if ltype not in LOOP_TYPES:
            raise URDFConversionError(
                f"{w} has unsupported type '{ltype}' (expected one of {', '.join(LOOP_TYPES)})"
            )
        frames = []
        for tag in ("link1", "link2"):
            e = el.find(tag)
            if e is None or not e.get("link"):
                raise URDFConversionError(f"{w} is missing <{tag} link=...>")
            if e.get("link") not in links:
                raise URDFConversionError(f"{w} <{tag}> refers to unknown link '{e.get('link')}'")
            frames.append(
                (
                    e.get("link"),
                    floats(e, "xyz", 3, f"{w} <{tag}>", (0, 0, 0)),
                    floats(e, "rpy", 3, f"{w} <{tag}>", (0, 0, 0)),
                )
            )
        if frames[0][0] == frames[1][0]:
            raise URDFConversionError(f"{w}: link1 and link2 are the same link '{frames[0][0]}'")
        axis = floats(el.find("axis"), "xyz", 3, f"{w} <axis>", (1, 0, 0))
        n = np.linalg.norm(axis)
        if n < 1e-12:
            raise URDFConversionError(f"{w} has a zero <axis>")
        loops.append(LoopSpec(name, ltype, *frames[0], *frames[1], axis=axis / n))
    return loops


def normalise_interface(text: str) -> str | None:
    """'hardware_interface/VelocityJointInterface', 'VelocityJointInterface', 'velocity' ->
    'velocity' (likewise position / effort); None if unknown."""
    s = text.strip().split("/")[-1].split(":")[-1].lower()
    for suffix in ("jointinterface", "interface", "_joint_interface", "_interface"):
        if s.endswith(suffix):
            s = s[: -len(suffix)]
            break
    s = s.rstrip("_")
    return s if s in ("velocity", "position", "effort") else None


def _read_transmission(el, tname: str, joint_names: set[str]) -> TransmissionSpec:
    """One ``<transmission>``; raises :class:`URDFConversionError` if it maps to no actuator."""
    w = f"transmission '{tname}'"
    jels = el.findall("joint")
    if len(jels) != 1:
        raise URDFConversionError(
            f"{w} has {len(jels)} <joint> elements; only single-joint transmissions are supported"
        )
    jel = jels[0]
    jname = jel.get("name")
    if not jname:
        raise URDFConversionError(f"{w} <joint> is missing the 'name' attribute")
    if jname not in joint_names:
        raise URDFConversionError(f"{w} refers to unknown joint '{jname}'")
    aels = el.findall("actuator")
    if len(aels) > 1:
        raise URDFConversionError(f"{w} has {len(aels)} <actuator> elements; expected one")
    ael = aels[0] if aels else None
    aname = (ael.get("name") if ael is not None else None) or tname
    hw = jel.findall("hardwareInterface") + jel.findall("hardware_interface")
    if not hw and ael is not None:
        hw = ael.findall("hardwareInterface") + ael.findall("hardware_interface")
    if not hw:
        raise URDFConversionError(f"{w} has no <hardwareInterface>")
    iface = normalise_interface(_text(hw[0]))
    if iface is None:
        raise URDFConversionError(
            f"{w} has unknown hardware interface '{_text(hw[0])}' "
            "(expected Velocity/Position/EffortJointInterface)"
        )
    reduction = 1.0
    if ael is not None:
        red = ael.find("mechanicalReduction")
        if red is None:
            red = ael.find("mechanical_reduction")
        if red is None:
            red = el.find("mechanicalReduction")
        if red is not None:
            try:
                reduction = float(_text(red))
            except ValueError:
                raise URDFConversionError(
                    f"{w} <mechanicalReduction> {_text(red)!r} is not a number"
                ) from None
            if not math.isfinite(reduction) or reduction == 0:
                raise URDFConversionError(f"{w} <mechanicalReduction> must be non-zero")
    return TransmissionSpec(tname, aname, jname, iface, reduction)


def _read_transmissions(root, joint_names: set[str], issues: Issues) -> list[TransmissionSpec]:
    """Every ``<transmission>`` that maps to an actuator; each other one is a warning (MuJoCo's
    import ignores all of them), or an error in strict mode."""
    out: list[TransmissionSpec] = []
    actuators: set[str] = set()
    for i, el in enumerate(root.findall("transmission")):
        tname = el.get("name") or f"transmission{i}"
        try:
            t = _read_transmission(el, tname, joint_names)
            if t.actuator in actuators:
                raise URDFConversionError(
                    f"transmission '{tname}': duplicate actuator name '{t.actuator}'"
                )
        except URDFConversionError as e:
            issues.lenient(str(e), "skipped: no actuator for it")
            continue
        actuators.add(t.actuator)
        out.append(t)
    return out


def _check_graph(parent_of: dict[str, str], links: list[str]) -> str:
    """Return the single root link; raise on cycles or several roots."""
    for start in links:
        seen = [start]
        cur = start
        while cur in parent_of:
            cur = parent_of[cur]
            if cur in seen:
                cyc = seen[seen.index(cur) :] + [cur]
                raise URDFConversionError(
                    "cycle in the joint graph: "
                    + " -> ".join(reversed(cyc))
                    + " (close loops with <loop_joint> instead)"
                )
            seen.append(cur)
    roots = [ln for ln in links if ln not in parent_of]
    if len(roots) != 1:
        raise URDFConversionError(
            f"the URDF has several root links ({', '.join(roots)}); every link but one must be "
            "the child of a joint"
        )
    return roots[0]


def _normalise_numbers(root) -> None:
    """Commas in number lists -> spaces, so that yourdfpy reads what :func:`floats` read."""
    for el in root.iter():
        for k in NUMERIC_ATTRS:
            v = el.get(k)
            if v is not None and "," in v:
                el.set(k, v.replace(",", " "))


def _yourdfpy_robot(root, name: str) -> yourdfpy.Robot:
    """yourdfpy's dataclasses for links, joints and materials, one element at a time, so that
    an element yourdfpy cannot read is named in the error."""
    robot = yourdfpy.Robot(name=name)
    readers = (
        ("link", yourdfpy.URDF._parse_link, robot.links),
        ("joint", yourdfpy.URDF._parse_joint, robot.joints),
        ("material", yourdfpy.URDF._parse_material, robot.materials),
    )
    for tag, read, into in readers:
        for el in root.findall(tag):
            try:
                into.append(read(el))
            except Exception as e:
                msg = " ".join(str(e).split()) or type(e).__name__
                raise URDFConversionError(
                    f"{tag} '{el.get('name')}': yourdfpy cannot read it ({msg})"
                ) from None
    return robot


def parse_urdf(
    path: str | Path, issues: Issues | None = None, data: bytes | None = None
) -> ParsedURDF:
    """Validate and read a URDF file (or ``data``, the file's text, e.g. from xacro)."""
    path = Path(path)
    issues = issues if issues is not None else Issues()
    root = _read_xml(path, issues, data)

    # links
    link_names: list[str] = []
    inertials: dict[str, Inertial] = {}
    capsules: set[tuple[str, str, int]] = set()
    for el in root.findall("link"):
        name = el.get("name")
        if not name:
            raise URDFConversionError("a <link> is missing the 'name' attribute")
        if name in link_names:
            raise URDFConversionError(f"duplicate link name '{name}'")
        link_names.append(name)
        w = f"link '{name}'"
        inert = _read_inertial(el, w)
        if inert is not None:
            inertials[name] = inert
        for kind in ("visual", "collision"):
            for i, g in enumerate(el.findall(kind)):
                _check_geometry(g, f"{w} <{kind}> #{i}")
                shape = g.find("geometry")[0]
                if shape.tag == "capsule":  # yourdfpy reads no capsule: give it a cylinder
                    capsules.add((name, kind, i))
                    shape.tag = "cylinder"
                m = g.find("material")
                if m is not None:
                    _check_material(m, f"{w} <{kind}> #{i} <material>")
    if not link_names:
        raise URDFConversionError(f"{path}: the <robot> has no <link>")
    link_set = set(link_names)

    # joints
    joint_names: list[str] = []
    parent_of: dict[str, str] = {}
    parent_joint_name: dict[str, str] = {}
    for el in root.findall("joint"):
        name = el.get("name")
        if not name:
            raise URDFConversionError("a <joint> is missing the 'name' attribute")
        if name in joint_names:
            raise URDFConversionError(f"duplicate joint name '{name}'")
        joint_names.append(name)
        parent, child = _check_joint(el, name, link_set)
        if child in parent_of:
            raise URDFConversionError(
                f"link '{child}' has two parents: joint '{parent_joint_name[child]}' "
                f"(parent '{parent_of[child]}') and joint '{name}' (parent '{parent}')"
            )
        parent_of[child] = parent
        parent_joint_name[child] = name
    joint_set = set(joint_names)
    root_link = _check_graph(parent_of, link_names)
    if root_link != "world" and "world" in link_set:
        raise URDFConversionError(
            f"link 'world' is the child of joint '{parent_joint_name['world']}'; 'world' is "
            "MuJoCo's world body, so only the root link may be named 'world'"
        )
    joint_type = {el.get("name"): el.get("type") for el in root.findall("joint")}

    # mimic
    mimics: list[MimicSpec] = []
    for el in root.findall("joint"):
        m = el.find("mimic")
        if m is None:
            continue
        name = el.get("name")
        w = f"joint '{name}' <mimic>"
        target = m.get("joint")
        if not target:
            raise URDFConversionError(f"{w} is missing the 'joint' attribute")
        if target not in joint_set:
            issues.lenient(
                f"{w} refers to unknown joint '{target}'", "mimic ignored (as MuJoCo's import does)"
            )
            continue
        if target == name:
            raise URDFConversionError(f"{w} refers to itself")
        bad = [(j, joint_type[j]) for j in (name, target) if joint_type[j] not in MIMIC_TYPES]
        if bad:
            what = " and ".join(f"joint '{j}' is {t}" for j, t in bad)
            issues.lenient(
                f"{w} targets joint '{target}': {what}, but a mimic couples two revolute, "
                "continuous or prismatic joints",
                "mimic ignored (as MuJoCo's import does)",
            )
            continue
        mimics.append(
            MimicSpec(name, target, scalar(m, "multiplier", w, 1.0), scalar(m, "offset", w, 0.0))
        )

    # global materials
    materials: dict[str, tuple[float, ...]] = {}
    for el in root.findall("material"):
        name = el.get("name")
        if not name:
            issues.lenient("a top-level <material> has no 'name'", "ignored (nothing refers to it)")
            root.remove(el)
            continue
        _check_material(el, f"material '{name}'")
        c = el.find("color")
        if c is not None:
            materials[name] = tuple(floats(c, "rgba", 4, "", (1, 1, 1, 1)))

    loops = _read_loops(root, link_set, joint_set)
    transmissions = _read_transmissions(root, joint_set, issues)

    # yourdfpy: links / joints / materials as dataclasses
    _normalise_numbers(root)
    robot = _yourdfpy_robot(root, root.get("name") or path.stem)
    links = {ln.name: ln for ln in robot.links}
    joints = {j.name: j for j in robot.joints}
    parent_joint = {c: joints[jn] for c, jn in parent_joint_name.items()}
    child_joints: dict[str, list[yourdfpy.Joint]] = {}
    for j in robot.joints:
        child_joints.setdefault(j.parent, []).append(j)
    return ParsedURDF(
        path=path,
        name=root.get("name") or path.stem,
        robot=robot,
        links=links,
        joints=joints,
        parent_joint=parent_joint,
        child_joints=child_joints,
        root=root_link,
        inertials=inertials,
        capsules=capsules,
        materials=materials,
        loops=loops,
        transmissions=transmissions,
        mimics=mimics,
    )
