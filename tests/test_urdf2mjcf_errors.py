"""Every malformed input gives one URDFConversionError whose message names the element."""

from __future__ import annotations

import dataclasses
import re
import struct
from pathlib import Path

import pytest

from scorpion_mjx.urdf2mjcf import (
    ConversionConfig,
    URDFConversionError,
    convert,
    load_config,
)
from scorpion_mjx.urdf2mjcf.config import config_from_dict, config_table

INERTIAL = """<inertial><mass value="{m}"/>
      <inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial>"""


def link(name, mass=0.5, inertia=1e-3, body=""):
    return f'  <link name="{name}">{INERTIAL.format(m=mass, i=inertia)}{body}</link>\n'


def joint(name, parent, child, jtype="continuous", extra=""):
    return (
        f'  <joint name="{name}" type="{jtype}"><parent link="{parent}"/>'
        f'<child link="{child}"/><axis xyz="0 0 1"/>{extra}</joint>\n'
    )


def robot(*parts: str) -> str:
    return '<?xml version="1.0"?>\n<robot name="r">\n' + "".join(parts) + "</robot>\n"


VALID = [link("a"), link("b"), joint("ab", "a", "b")]
LOOP = (
    '  <loop_joint name="lp" type="revolute"><link1 link="a" xyz="0 0 0"/>'
    '<link2 link="{l2}" xyz="{x} 0 0"/><axis xyz="0 0 1"/></loop_joint>\n'
)
MESH = '<collision><geometry><mesh filename="{f}"/></geometry></collision>'

CASES = {
    "not_robot_root": ("<?xml version='1.0'?>\n<mujoco/>\n", r"root element is <mujoco>"),
    "unparsable_xml": ("<robot name='r'><link name='a'></robot>", r"cannot parse URDF XML"),
    "unknown_parent_link": (
        robot(link("a"), link("b"), joint("ab", "ghost", "b")),
        r"joint 'ab' refers to unknown parent link 'ghost'",
    ),
    "unknown_child_link": (
        robot(link("a"), link("b"), joint("ab", "a", "ghost")),
        r"joint 'ab' refers to unknown child link 'ghost'",
    ),
    "unknown_link_in_loop": (
        robot(*VALID, LOOP.format(l2="ghost", x=0)),
        r"loop_joint 'lp' <link2> refers to unknown link 'ghost'",
    ),
    "two_parents": (
        robot(link("a"), link("b"), link("c"), joint("ab", "a", "b"), joint("cb", "c", "b")),
        r"link 'b' has two parents: joint 'ab' .* and joint 'cb'",
    ),
    "cycle": (
        robot(
            link("a"),
            link("b"),
            link("c"),
            joint("ab", "a", "b"),
            joint("bc", "b", "c"),
            joint("ca", "c", "a"),
        ),
        r"cycle in the joint graph: .*'?a'? -> .*b.* -> .*c",
    ),
    "several_roots": (
        robot(link("a"), link("b"), link("c"), joint("ab", "a", "b")),
        r"several root links \(a, c\)",
    ),
    "loop_frames_apart": (
        robot(*VALID, LOOP.format(l2="b", x=0.0123)),
        r"loop_joint 'lp'.*12\.3\d* mm apart",
    ),
    "zero_mass_moving_link": (
        robot(link("a"), link("b", mass=0), joint("ab", "a", "b")),
        r"link 'b' moves \(joint 'ab'\) but has mass 0",
    ),
    "missing_inertial_moving_link": (
        robot(link("a"), '  <link name="b"/>\n', joint("ab", "a", "b")),
        r"link 'b' moves \(joint 'ab'\) but has mass 0",
    ),
    "negative_mass": (
        robot(link("a"), link("b", mass=-1), joint("ab", "a", "b", "fixed")),
        r"link 'b' has negative mass",
    ),
    "inertia_not_positive_definite": (
        robot(link("a"), link("b", inertia=-1e-3), joint("ab", "a", "b")),
        r"link 'b' <inertial><inertia> is not positive definite",
    ),
    "unknown_joint_type": (
        robot(link("a"), link("b"), joint("ab", "a", "b", "hinge")),
        r"joint 'ab' has unknown type 'hinge'",
    ),
    "missing_mesh_file": (
        robot(link("a", body=MESH.format(f="meshes/none.stl")), link("b"), joint("ab", "a", "b")),
        r"link 'a' <collision> #0: mesh file 'meshes/none.stl' not found",
    ),
    "missing_package_mesh": (
        robot(
            link("a", body=MESH.format(f="package://nopkg/m.stl")), link("b"), joint("ab", "a", "b")
        ),
        r"link 'a' <collision> #0: mesh 'package://nopkg/m.stl' not found",
    ),
    "duplicate_link": (
        robot(link("a"), link("b"), link("a"), joint("ab", "a", "b")),
        r"duplicate link name 'a'",
    ),
    "duplicate_joint": (
        robot(link("a"), link("b"), link("c"), joint("ab", "a", "b"), joint("ab", "b", "c")),
        r"duplicate joint name 'ab'",
    ),
    "bad_number": (
        robot(link("a"), link("b"), joint("ab", "a", "b", extra='<origin xyz="0 zero 0"/>')),
        r"joint 'ab' <origin>: xyz='0 zero 0' is not a list of numbers",
    ),
    "unknown_loop_type": (
        robot(*VALID, LOOP.format(l2="b", x=0).replace("revolute", "prismatic")),
        r"loop_joint 'lp' has unsupported type 'prismatic'",
    ),
    "zero_axis": (
        robot(
            link("a"),
            link("b"),
            joint("ab", "a", "b").replace('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>'),
        ),
        r"joint 'ab' has a zero <axis>",
    ),
    "unknown_geometry": (
        robot(
            link("a", body='<visual><geometry><cone radius="1" length="1"/></geometry></visual>'),
            link("b"),
            joint("ab", "a", "b"),
        ),
        r"link 'a' <visual> #0: unsupported geometry <cone>",
    ),
    # -- what MuJoCo's import refuses, refused by the converter naming the element ----------
    "two_inertials": (
        robot(
            link("a"),
            f'  <link name="b">{INERTIAL.format(m=1, i=1e-3)}'
            f"{INERTIAL.format(m=2, i=1e-3)}</link>\n",
            joint("ab", "a", "b"),
        ),
        r"link 'b' has 2 <inertial> elements; a link has at most one",
    ),
    "mesh_scale_zero": (
        robot(
            link("a", body=MESH.format(f="m.stl").replace("/>", ' scale="0 1 1"/>', 1)),
            link("b"),
            joint("ab", "a", "b"),
        ),
        r"link 'a' <collision> #0 <geometry><mesh>: scale='0 1 1' has a zero component",
    ),
    "world_not_root": (
        robot(link("a"), link("world"), joint("aw", "a", "world")),
        r"link 'world' is the child of joint 'aw'; 'world' is MuJoCo's world body",
    ),
    "point_mass_on_a_moving_link": (
        robot(link("a"), link("b", mass=1, inertia=0), joint("ab", "a", "b")),
        r"link 'b' moves \(joint 'ab'\) but it has no inertia with three positive principal",
    ),
    "massless_link_moving_a_massless_welded_child": (
        robot(
            link("a"),
            link("b", mass=0),
            link("c", mass=0),
            joint("ab", "a", "b"),
            joint("bc", "b", "c", "fixed"),
        ),
        r"link 'b' moves \(joint 'ab'\) but has mass 0 \(nor do the links welded to it\)",
    ),
    "semidefinite_inertia_on_a_fixed_link": (
        robot(
            link("a"),
            '  <link name="b"><inertial><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" '
            'iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>\n',
            joint("ab", "a", "b", "fixed"),
        ),
        r"link 'b' <inertial><inertia> is not positive definite \(principal moments 0, ",
    ),
    "ball_limit_with_nonzero_lower": (
        robot(
            link("a"),
            link("b"),
            joint("ab", "a", "b", "spherical", '<limit lower="-1" upper="1"/>'),
        ),
        r"joint 'ab' \(spherical\) <limit lower=-1>: a MuJoCo ball joint limits only",
    ),
    "yourdfpy_cannot_read_an_element": (
        robot(link("a"), link("b"), joint("ab", "a", "b", extra='<calibration rising="x"/>')),
        r"^joint 'ab': yourdfpy cannot read it \(could not convert string to float: 'x'\)$",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_malformed_input(case, tmp_path):
    text, match = CASES[case]
    p = tmp_path / f"{case}.urdf"
    p.write_text(text)
    with pytest.raises(URDFConversionError, match=match) as info:
        convert(p)
    assert "\n" not in str(info.value)


def test_missing_file(tmp_path):
    with pytest.raises(URDFConversionError, match=r"URDF file not found: .*nothing\.urdf"):
        convert(tmp_path / "nothing.urdf")


# -- meshes MuJoCo cannot read: the error names the URDF element, not the generated MJCF -----

BAD_MESHES = {
    "stl_wrong_size": (
        "bad.stl",
        b"\0" * 80 + struct.pack("<I", 10) + b"\0" * 100,
        r"link 'a' <collision> #0: mesh 'bad\.stl' is not a valid STL file \(binary header says "
        r"10 triangles, so 584 bytes, but the file has 184\)",
    ),
    "stl_too_short": (
        "short.stl",
        b"\0" * 20,
        r"link 'a' <collision> #0: mesh 'short\.stl' is not a valid STL file \(20 bytes",
    ),
    "dae_truncated": (
        "bad.dae",
        b"<?xml version='1.0'?><COLLADA><library_geometries><geometry>",
        r"link 'a' <collision> #0: cannot read mesh 'bad\.dae': not a valid DAE file",
    ),
    "obj_too_few_vertices": (
        "flat.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        r"link 'a' <collision> #0: MuJoCo cannot use mesh 'flat\.obj': .*at least 4 vertices",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_MESHES))
def test_unreadable_mesh_names_the_element(case, tmp_path):
    fname, data, match = BAD_MESHES[case]
    (tmp_path / fname).write_bytes(data)
    p = tmp_path / "m.urdf"
    p.write_text(robot(link("a", body=MESH.format(f=fname)), link("b"), joint("ab", "a", "b")))
    with pytest.raises(URDFConversionError, match=match) as info:
        convert(p)
    assert "\n" not in str(info.value)


def test_ascii_stl_is_converted_to_binary(tmp_path):
    """MuJoCo reads binary STL only; an ASCII STL is converted (trimesh), not refused."""
    tri = ["0 0 0", "1 0 0", "0 1 0", "0 0 1"]
    faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    body = "".join(
        "facet normal 0 0 0\nouter loop\n"
        + "".join(f"vertex {tri[i]}\n" for i in f)
        + "endloop\nendfacet\n"
        for f in faces
    )
    (tmp_path / "tet.stl").write_text(f"solid tet\n{body}endsolid tet\n")
    p = tmp_path / "m.urdf"
    p.write_text(robot(link("a", body=MESH.format(f="tet.stl")), link("b"), joint("ab", "a", "b")))
    res = convert(p)
    data = res.assets["tet.stl"]
    assert len(data) == 84 + 50 * struct.unpack("<I", data[80:84])[0] == 84 + 50 * 4
    assert res.compile().nmesh == 1


def test_obj_mujoco_refuses_is_converted_to_stl(tmp_path):
    """An OBJ whose face refers to a normal that is not there: MuJoCo's decoder refuses it
    (without naming the mesh); the converter finds it, converts it with trimesh and warns."""
    (tmp_path / "t.obj").write_text(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\n"
        "f 1//1 3//1 2//1\nf 1//1 2//1 4//1\nf 1//1 4//1 3//9\nf 2//1 3//1 4//1\n"
    )
    p = tmp_path / "m.urdf"
    p.write_text(robot(link("a", body=MESH.format(f="t.obj")), link("b"), joint("ab", "a", "b")))
    res = convert(p)
    assert sorted(res.assets) == ["t.stl"]
    hits = [w for w in res.report["warnings"] if "MuJoCo's OBJ reader refuses 't.obj'" in w]
    assert len(hits) == 1 and hits[0].startswith("link 'a' <collision> #0: ")
    assert res.compile().nmesh == 1


def test_mesh_search_path(tmp_path):
    """A mesh path relative to a search folder (PyBullet's setAdditionalSearchPath, the
    converter's mesh_search_path / --mesh-dir): folder/path, then folder/<file name>."""
    (tmp_path / "assets" / "meshes").mkdir(parents=True)
    (tmp_path / "assets" / "meshes" / "m.stl").write_bytes(_tetra_stl(1.0))
    (tmp_path / "assets" / "p.stl").write_bytes(_tetra_stl(2.0))
    (tmp_path / "urdf").mkdir()
    p = tmp_path / "urdf" / "m.urdf"
    p.write_text(
        robot(
            link("a", body=MESH.format(f="meshes/m.stl")),
            link("b", body=MESH.format(f="package://pkg/somewhere/p.stl")),
            joint("ab", "a", "b"),
        )
    )
    with pytest.raises(URDFConversionError, match=r"mesh file 'meshes/m\.stl' not found"):
        convert(p)
    res = convert(p, ConversionConfig(mesh_search_path=(str(tmp_path / "assets"),)))
    assert sorted(res.assets) == ["m.stl", "p.stl"]


def _tetra_stl(size: float) -> bytes:
    verts = [(0, 0, 0), (size, 0, 0), (0, size, 0), (0, 0, size)]
    faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    out = b"\0" * 80 + struct.pack("<I", len(faces))
    for f in faces:
        out += struct.pack("<3f", 0, 0, 0)
        for i in f:
            out += struct.pack("<3f", *verts[i])
        out += b"\0\0"
    return out


# -- what MuJoCo's import accepts with an interpretation: a warning, or an error in strict mode

LENIENT = {
    "limit_lower_above_upper": (
        robot(
            link("a"), link("b"), joint("ab", "a", "b", "revolute", '<limit lower="1" upper="-1"/>')
        ),
        r"joint 'ab' <limit>: lower 1 > upper -1",
        lambda m: not m.jnt_limited[m.joint("ab").id],
    ),
    "mimic_on_a_fixed_joint": (
        robot(
            link("a"),
            link("b"),
            link("c"),
            joint("ab", "a", "b"),
            joint("bc", "b", "c", "fixed", '<mimic joint="ab"/>'),
        ),
        r"joint 'bc' <mimic> targets joint 'ab': joint 'bc' is fixed",
        lambda m: m.neq == 0,
    ),
    "mimic_targets_a_fixed_joint": (
        robot(
            link("a"),
            link("b"),
            link("c"),
            joint("ab", "a", "b", "fixed"),
            joint("bc", "b", "c", "continuous", '<mimic joint="ab"/>'),
        ),
        r"joint 'bc' <mimic> targets joint 'ab': joint 'ab' is fixed",
        lambda m: m.neq == 0,
    ),
    "content_after_robot": (
        robot(*VALID) + "trailing text\n",
        r"m\.urdf: content after </robot> \(line \d+\): 'trailing text'",
        lambda m: m.njnt == 2,
    ),
    "massless_floating_root": (
        robot(link("a", mass=0), link("b"), joint("ab", "a", "b")),
        r"link 'a' is the floating root \(free_joint = true\) but has mass 0",
        lambda m: m.njnt == 1 and m.jnt_type[0] == 3,  # fixed base: only the hinge
    ),
    "mimic_unknown_joint": (
        robot(link("a"), link("b"), joint("ab", "a", "b", extra='<mimic joint="zz"/>')),
        r"joint 'ab' <mimic> refers to unknown joint 'zz'",
        lambda m: m.neq == 0,
    ),
    "nameless_material": (
        robot(*VALID, '  <material><color rgba="1 0 0 1"/></material>\n'),
        r"a top-level <material> has no 'name'",
        lambda m: m.njnt == 2,
    ),
}


@pytest.mark.parametrize("case", sorted(LENIENT))
def test_lenient_by_default_strict_refuses(case, tmp_path):
    text, match, check = LENIENT[case]
    p = tmp_path / "m.urdf"
    p.write_text(text)
    res = convert(p)
    hits = [w for w in res.report["warnings"] if re.search(match, w)]
    assert len(hits) == 1, res.report["warnings"]
    assert check(res.compile())
    with pytest.raises(URDFConversionError, match=match + r".*\(strict mode\)$"):
        convert(p, ConversionConfig(strict=True))


def test_strict_is_a_config_key(tmp_path):
    c = tmp_path / "c.toml"
    c.write_text('strict = true\nmesh_search_path = ["meshes"]\n[xacro_args]\nside = "left"\n')
    cfg = load_config(c)
    assert cfg.strict is True and cfg.xacro_args == {"side": "left"}
    assert cfg.mesh_search_path == (str(tmp_path / "meshes"),)
    with pytest.raises(URDFConversionError, match=r"strict must be true or false"):
        config_from_dict({"strict": "yes"})


def test_robot_without_name_and_commas_in_numbers(tmp_path):
    """yourdfpy refused both (a KeyError, 'could not convert string to float: 0.07,')."""
    p = tmp_path / "nameless.urdf"
    p.write_text(
        robot(
            link("a"), link("b"), joint("ab", "a", "b", extra='<origin xyz="0.07, 0, 0.5"/>')
        ).replace('<robot name="r">', "<robot>")
    )
    res = convert(p, ConversionConfig(free_joint=False))
    assert res.report["model_name"] == "nameless"
    m = res.compile()
    assert list(m.body("b").pos) == pytest.approx([0.07, 0, 0.5])


def test_floating_joint_must_be_top_level(tmp_path):
    p = tmp_path / "f.urdf"
    p.write_text(robot(link("a"), link("b"), joint("ab", "a", "b", "floating")))
    with pytest.raises(URDFConversionError, match=r"joint 'ab' is floating"):
        convert(p)
    # from a root link named "world" it is the free joint
    p.write_text(
        robot('  <link name="world"/>\n', link("b"), joint("wb", "world", "b", "floating"))
    )
    m = convert(p, ConversionConfig(free_joint=False)).compile()
    assert m.joint(0).name == "wb" and m.jnt_type[0] == 0


def test_massless_fixed_links_are_fine(tmp_path):
    p = tmp_path / "m.urdf"
    p.write_text(robot(*VALID, '  <link name="frame"/>\n', joint("bf", "b", "frame", "fixed")))
    m = convert(p).compile()
    assert m.body("frame").mass[0] == 0


# -- config ----------------------------------------------------------------------------------


def test_config_unknown_key_names_it(tmp_path):
    p = tmp_path / "c.toml"
    p.write_text('model_name = "x"\n[option]\ntimestep = 0.001\nsubsteps = 3\n')
    with pytest.raises(URDFConversionError, match=r"unknown key 'option\.substeps'"):
        load_config(p)
    p.write_text("colour = 1\n")
    with pytest.raises(URDFConversionError, match=r"unknown key 'colour'"):
        load_config(p)
    p.write_text("[joints.overrides.knee]\nstiffness = 1\n")
    with pytest.raises(URDFConversionError, match=r"joints\.overrides\.knee\.stiffness"):
        load_config(p)


@pytest.mark.parametrize(
    "data, match",
    [
        ({"option": {"integrator": "leapfrog"}}, r"integrator = 'leapfrog'"),
        ({"root_pos": [0, 0]}, r"root_pos must have 3 numbers"),
        ({"root_pos": "high"}, r"root_pos must be 'auto'"),
        ({"loops": {"mode": "weld"}}, r"revolute_loop_mode"),
        ({"option": {"timestep": -1}}, r"timestep must be positive"),
        ({"contact": {"condim": 2}}, r"condim must be 1, 3, 4 or 6"),
        ({"actuators": {"gains": {"velocity": {"kd": 1}}}}, r"actuators\.gains\.velocity\.kd"),
    ],
)
def test_config_bad_values(data, match):
    with pytest.raises(URDFConversionError, match=match):
        config_from_dict(data)


def test_config_loads_sections(tmp_path):
    p = tmp_path / "c.toml"
    p.write_text(
        """model_name = "bot"
root_pos = [0, 0, 0.3]
[package_dirs]
pkg = "desc"
[option]
timestep = 0.004
iterations = 4
[joints]
armature = 0.001
[joints.overrides."leg_*"]
damping = 0.2
[loops]
mode = "hinge"
solref = [0.008, 1]
[contact]
floor_contact_links = ["foot_*"]
[contact.link_friction]
"foot_*" = [1.2]
[actuators.gains]
motor_left = { kv = 4.0 }
[scene]
floor_size = [2, 2, 0.1]
"""
    )
    cfg = load_config(p)
    assert cfg.model_name == "bot" and cfg.robot_filename == "bot.xml"
    assert cfg.root_pos == (0.0, 0.0, 0.3)
    assert cfg.timestep == 0.004 and cfg.iterations == 4
    assert cfg.joint_armature == 0.001
    assert cfg.joint_overrides == {"leg_*": {"damping": 0.2}}
    assert cfg.revolute_loop_mode == "hinge" and cfg.loop_solref == (0.008, 1.0)
    assert cfg.floor_contact_links == ("foot_*",)
    assert cfg.link_friction == {"foot_*": (1.2, 0.005, 0.0001)}
    assert cfg.actuator_gains == {"motor_left": {"kv": 4.0}}
    assert cfg.floor_size == (2.0, 2.0, 0.1)
    assert Path(cfg.package_dirs["pkg"]) == tmp_path / "desc"
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.timestep = 1.0  # frozen


def test_config_fields_are_documented():
    for f in dataclasses.fields(ConversionConfig):
        assert f.metadata.get("doc"), f.name


def test_docs_config_table_is_current():
    """docs/converter.md's key table is config_table()'s output (regenerate it from there)."""
    doc = (Path(__file__).parents[1] / "docs" / "converter.md").read_text()
    begin = "<!-- config table: scorpion_mjx.urdf2mjcf.config.config_table() -->\n"
    table = doc.split(begin, 1)[1].split("<!-- end of config table -->", 1)[0]
    assert table == config_table()


def test_xml_version_zero_declaration_is_tolerated(tmp_path):
    p = tmp_path / "v.urdf"
    p.write_text(robot(*VALID).replace('<?xml version="1.0"?>', '<?xml version="0.0" ?>'))
    assert convert(p).report["njnt"] == 2


def test_triangle_inequality_error_and_balance_option(tmp_path):
    bad = (
        '  <link name="b"><inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" '
        'iyy="1e-3" iyz="0" izz="5e-3"/></inertial></link>\n'
    )
    p = tmp_path / "t.urdf"
    p.write_text(robot(link("a"), bad, joint("ab", "a", "b")))
    with pytest.raises(URDFConversionError, match=r"link 'b' .*triangle inequality"):
        convert(p)
    m = convert(p, ConversionConfig(balance_inertia=True)).compile()
    assert m.body("b").mass[0] == 1


def test_revolute_without_range_is_unlimited_with_a_warning(tmp_path):
    """As MuJoCo's URDF import: a revolute joint without a usable <limit> range is a hinge
    without limits; the report says so."""
    p = tmp_path / "u.urdf"
    p.write_text(
        robot(
            link("a"),
            link("b"),
            link("c"),
            joint("ab", "a", "b", "revolute"),
            joint("bc", "b", "c", "revolute", '<limit lower="0" upper="0"/>'),
        )
    )
    res = convert(p)
    m = res.compile()
    assert not m.jnt_limited[m.joint("ab").id] and not m.jnt_limited[m.joint("bc").id]
    assert len(res.report["warnings"]) == 2 and "joint 'ab'" in res.report["warnings"][0]
