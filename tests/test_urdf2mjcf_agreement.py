"""The converter agrees with MuJoCo's own URDF import (scorpion_mjx.urdf2mjcf.agreement):
bodies, joints, masses, full inertias, axes, ranges, mimics, world poses and the mass matrix
at q = 0 and random q, fixed and floating base, fused and unfused, on our own URDFs, on small
files that use what MuJoCo's import accepts with an interpretation, and on the CI subset of
the corpus of published robots (scorpion_mjx.urdf2mjcf.corpus; the full corpus is
``python -m scorpion_mjx.urdf2mjcf.corpus``)."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from scorpion_mjx.urdf2mjcf import ConversionConfig, convert
from scorpion_mjx.urdf2mjcf.agreement import VARIANTS, check_file
from scorpion_mjx.urdf2mjcf.corpus import CI_SUBSET, SOURCES

ASSETS = Path(__file__).parent / "assets" / "urdf"


def explain(res) -> str:
    lines = [f"MuJoCo: {res.mujoco_error}", f"converter: {res.convert_error}"]
    lines += [f"{k}: {v}" for k, v in res.skipped.items()]
    for v in res.variants:
        lines += [f"[{v.variant.label}] {m}" for m in v.mismatches[:5]]
    return "\n".join(lines)


@pytest.mark.parametrize("name", ["arm", "tree", "mesh_robot", "quadruped", "fourbar"])
def test_own_urdfs_agree_with_mujoco_import(name, tmp_path):
    """MuJoCo's import ignores <loop_joint>: on a URDF with loops the tree is compared, unfused
    only (the loop's sites and contact exclusions keep bodies MuJoCo would fuse)."""
    loops = name.startswith("fourbar")
    variants = tuple(v for v in VARIANTS if not (loops and v.fuse))
    res = check_file(ASSETS / f"{name}.urdf", tmp_path, variants=variants)
    assert res.mujoco_loads and res.converts and res.agrees, explain(res)
    assert len(res.variants) + len(res.skipped) == len(variants)
    assert len(res.variants) >= 2


INERTIAL = (
    '<inertial><origin xyz="0.01 0 0"/><mass value="{m}"/><inertia ixx="{i}" ixy="{o}" '
    'ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial>'
)


def link(name, mass=0.5, inertia=2e-3, off=1e-4, body=""):
    return f'<link name="{name}">{INERTIAL.format(m=mass, i=inertia, o=off)}{body}</link>\n'


def joint(name, parent, child, jtype="revolute", extra='<limit lower="-1" upper="1"/>'):
    return (
        f'<joint name="{name}" type="{jtype}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="0.1 0.02 0.3" rpy="0.3 -0.2 0.5"/><axis xyz="0 0.6 0.8"/>{extra}</joint>\n'
    )


def robot(*parts, tail=""):
    return '<?xml version="1.0"?>\n<robot name="r">\n' + "".join(parts) + "</robot>\n" + tail


BOX = '<collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>'

#: URDFs MuJoCo's import loads only by an interpretation the converter now applies too (each
#: was refused or mis-converted before): name -> (text, how many variants must be compared).
QUIRKS = {
    "zero_inertia_on_a_massive_fixed_link": (
        robot(
            link("a", body=BOX),
            link("b"),
            link("tip", mass=0.3, inertia=0, off=0),
            joint("ab", "a", "b"),
            joint("bt", "b", "tip", "fixed", ""),
        ),
        4,
    ),
    "massless_floating_root_with_massive_welded_links": (
        robot(
            link("a", mass=0, inertia=0, off=0),
            link("w"),
            link("b"),
            joint("aw", "a", "w", "fixed", ""),
            joint("ab", "a", "b"),
        ),
        4,
    ),
    "massless_root_is_a_fixed_base": (
        robot(link("a", mass=0, inertia=0, off=0), link("b"), joint("ab", "a", "b")),
        2,  # MuJoCo's import cannot float a massless base either
    ),
    "lower_above_upper_is_unlimited": (
        robot(link("a"), link("b"), joint("ab", "a", "b", extra='<limit lower="1" upper="-1"/>')),
        4,
    ),
    "only_a_lower_limit_is_unlimited": (
        robot(link("a"), link("b"), joint("ab", "a", "b", extra='<limit lower="-0.5"/>')),
        4,
    ),
    "spherical_is_a_ball_joint": (
        robot(
            link("a"),
            link("b"),
            link("c"),
            joint("ab", "a", "b", "spherical", ""),
            joint("bc", "b", "c", "spherical", '<limit lower="0" upper="0.7"/>'),
        ),
        4,
    ),
    "planar_is_two_slides_and_a_hinge": (
        robot(
            link("a"), link("b"), joint("ab", "a", "b", "planar", '<limit lower="-1" upper="2"/>')
        ),
        4,
    ),
    "mimic_on_a_fixed_joint_is_ignored": (
        robot(
            link("a"),
            link("b"),
            link("c"),
            joint("ab", "a", "b"),
            joint("bc", "b", "c", "fixed", '<mimic joint="ab"/>'),
        ),
        4,
    ),
    "mimic_between_hinges": (
        robot(
            link("a"),
            link("b"),
            link("c"),
            joint("ab", "a", "b"),
            joint(
                "bc",
                "b",
                "c",
                "revolute",
                '<limit lower="-1" upper="1"/><mimic joint="ab" multiplier="-2" offset="0.1"/>',
            ),
        ),
        4,
    ),
    "content_after_the_robot_element": (
        robot(link("a"), link("b"), joint("ab", "a", "b"), tail="\0"),
        4,
    ),
    "capsule_geometry": (
        robot(
            link("a", body=BOX),
            link(
                "b",
                body=BOX.replace(
                    '<box size="0.1 0.1 0.1"/>', '<capsule radius="0.02" length="0.2"/>'
                ),
            ),
            joint("ab", "a", "b"),
        ),
        4,
    ),
    "massless_link_with_inertia_welded_to_a_moving_one": (
        robot(
            link("a"),
            link("b"),
            link("c", mass=0, inertia=3e-3, off=0),
            joint("ab", "a", "b"),
            joint("bc", "b", "c", "fixed", ""),
        ),
        4,
    ),
}


@pytest.mark.parametrize("case", sorted(QUIRKS))
def test_what_mujoco_accepts_converts_and_agrees(case, tmp_path):
    text, nvariants = QUIRKS[case]
    p = tmp_path / "src" / f"{case}.urdf"
    p.parent.mkdir()
    p.write_bytes(text.encode())
    res = check_file(p, tmp_path / "work")
    assert res.mujoco_loads and res.converts and res.agrees, explain(res)
    assert len(res.variants) == nvariants, explain(res)


def test_point_mass_is_written_as_diaginertia(tmp_path):
    p = tmp_path / "p.urdf"
    p.write_text(QUIRKS["zero_inertia_on_a_massive_fixed_link"][0])
    res = convert(p, ConversionConfig(free_joint=False))
    assert '<inertial pos="0.01 0 0" mass="0.3" diaginertia="0 0 0"/>' in res.robot_xml
    assert any("a point mass" in w for w in res.report["warnings"])


def test_agreement_detects_a_difference(tmp_path):
    """The comparison can fail: a converted model with one joint range changed disagrees."""
    from scorpion_mjx.urdf2mjcf.agreement import Variant, compare, mujoco_import, variant_compiler

    p = ASSETS / "arm.urdf"
    v = Variant(floating=False, fuse=False)
    cfg = ConversionConfig(free_joint=False, root_pos=(0, 0, 0))
    ref = mujoco_import(p, tmp_path, cfg, variant_compiler(cfg, v))
    ours = convert(p, cfg).compile(scene=False)
    assert compare(ours, ref, v).ok
    ours.jnt_range[0] += 0.01
    ours.body_mass[2] *= 1.1
    bad = compare(ours, ref, v).mismatches
    assert any("range" in m for m in bad) and any("mass" in m for m in bad), bad
    ours = convert(p, cfg).compile(scene=False)
    ours.body_pos[2] += 1e-4
    res = compare(ours, ref, v)
    assert not res.ok and res.pose_err == pytest.approx(1e-4, rel=1e-3)


CI_CASES = [(s, f) for s, files in CI_SUBSET.items() for f in files]


@pytest.mark.parametrize("source, rel", CI_CASES, ids=[f"{s}/{f}" for s, f in CI_CASES])
def test_corpus_ci_subset(source, rel, tmp_path):
    """Published robots: MuJoCo loads it -> the converter converts it and agrees; MuJoCo
    refuses it -> so does the converter (an error naming the element), or it converts it."""
    src = SOURCES[source]
    if src.root() is None:
        pytest.skip(f"{source} is not installed ({src.install})")
    if not (src.root() / rel).is_file():
        pytest.skip(f"{rel} is not in this version of {source}")
    res = check_file(src.root() / rel, tmp_path, src.config())
    assert res.passed, explain(res)
    if res.mujoco_loads:
        assert len(res.variants) >= 2, explain(res)
    elif not res.converts:
        assert "'" in res.convert_error, res.convert_error  # names the element


def test_massless_base_floats_when_welded_links_carry_mass(tmp_path):
    p = tmp_path / "f.urdf"
    p.write_text(QUIRKS["massless_floating_root_with_massive_welded_links"][0])
    res = convert(p)
    m = res.compile()
    assert res.report["free_joint"] == "a_free" and m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert res.report["warnings"] == []
    np.testing.assert_allclose(m.body_subtreemass[m.body("a").id], 1.0)
