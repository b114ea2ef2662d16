"""The MJX / MuJoCo Warp report of a converted model (scorpion_mjx.urdf2mjcf.mjx_check)."""

from __future__ import annotations

import pytest

from scorpion_mjx.urdf2mjcf import ConversionConfig, convert
from scorpion_mjx.urdf2mjcf.cli import main
from scorpion_mjx.urdf2mjcf.mjx_check import JAX_PAIRS, MESH_PRIMITIVE_VERTS, check, collision_pairs

INERTIAL = (
    '<inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" '
    'izz="1e-3"/></inertial>'
)


def link(name: str, geom: str) -> str:
    return (
        f'<link name="{name}">{INERTIAL}<collision><geometry>{geom}</geometry></collision></link>'
    )


def joint(name: str, parent: str, child: str, x: float) -> str:
    return (
        f'<joint name="{name}" type="continuous"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{x} 0 0"/><axis xyz="0 0 1"/></joint>'
    )


def write(tmp_path, *parts: str, extra: dict | None = None):
    p = tmp_path / "r.urdf"
    p.write_text('<?xml version="1.0"?><robot name="r">' + "".join(parts) + "</robot>")
    for name, data in (extra or {}).items():
        (tmp_path / name).write_bytes(data)
    return p


def sphere_stl(subdivisions: int) -> bytes:
    trimesh = pytest.importorskip("trimesh")
    return bytes(trimesh.creation.icosphere(subdivisions=subdivisions).export(file_type="stl"))


def test_floor_only_contacts_are_clean(tmp_path):
    """The default contact policy (robot geoms touch only the floor): plane pairs only."""
    p = write(
        tmp_path,
        link("a", '<box size="0.1 0.1 0.1"/>'),
        link("b", '<cylinder radius="0.05" length="0.1"/>'),
        link("c", '<capsule radius="0.05" length="0.1"/>'),
        joint("ab", "a", "b", 0.3),
        joint("ac", "a", "c", -0.3),
    )
    res = convert(p)
    assert res.report["mjx"] == []
    assert res.report["collision_pairs"] == 3  # each geom with the floor


CHAIN = (  # a chain a-b-c-d-e: neighbours never collide (MuJoCo's parent-child filter)
    link("a", '<box size="0.1 0.1 0.1"/>'),
    link("b", '<sphere radius="0.05"/>'),
    link("c", '<cylinder radius="0.05" length="0.1"/>'),
    link("d", '<mesh filename="ball.stl"/>'),
    link("e", '<capsule radius="0.05" length="0.1"/>'),
    joint("ab", "a", "b", 0.3),
    joint("bc", "b", "c", 0.3),
    joint("cd", "c", "d", 0.3),
    joint("de", "d", "e", 0.3),
)


def test_unsupported_pairs_and_large_meshes_are_reported(tmp_path):
    p = write(tmp_path, *CHAIN, extra={"ball.stl": sphere_stl(3)})  # a 642-vertex hull
    res = convert(p, ConversionConfig(self_collision=True))
    lines = res.report["mjx"]
    assert any("MJX-JAX: unsupported: 1 cylinder-box collision pair" in ln for ln in lines), lines
    # the mesh meets the box (a convex-convex pair) and the sphere (a primitive)
    slow = [ln for ln in lines if "MJX-JAX: slow: mesh 'ball'" in ln]
    assert len(slow) == 1 and "at most 32" in slow[0], lines
    p = write(tmp_path, *CHAIN[1:4], *CHAIN[6:8], extra={"ball.stl": sphere_stl(3)})  # b-c-d
    lines = convert(p, ConversionConfig(self_collision=True)).report["mjx"]
    assert len(lines) == 1 and f"at most {MESH_PRIMITIVE_VERTS}" in lines[0], lines
    out = tmp_path / "out"
    assert main([str(p), "--out", str(out)]) == 0  # default config: floor contacts only


def test_cli_prints_the_report(tmp_path, capsys):
    p = write(tmp_path, *CHAIN[:3], *CHAIN[5:7])
    cfg = tmp_path / "c.toml"
    cfg.write_text("[contact]\nself_collision = true\n")
    assert main([str(p), "--config", str(cfg), "--out", str(tmp_path / "o")]) == 0
    out = capsys.readouterr().out
    assert "MJX-JAX: unsupported: 1 cylinder-box collision pair" in out


def test_table_and_pairs_match_the_installed_mjx(tmp_path):
    """One copy of MJX's rules is kept here (no JAX import in the converter): it must be the
    installed MJX's, and MJX must raise exactly where the report says unsupported."""
    cd = pytest.importorskip("mujoco.mjx._src.collision_driver")
    from mujoco import mjx

    assert {(int(a), int(b)) for a, b in cd._COLLISION_FUNC} == set(JAX_PAIRS)
    p = write(tmp_path, *CHAIN[:3], *CHAIN[5:7])
    for self_collision in (False, True):
        res = convert(p, ConversionConfig(self_collision=self_collision))
        m = res.compile()
        assert collision_pairs(m) == sorted((g1, g2) for g1, g2, _ in cd.geom_pairs(m))
        findings = check(m)
        if findings:
            with pytest.raises(NotImplementedError, match="collisions not implemented"):
                mjx.put_model(m)
        else:
            mjx.put_model(m)
    assert findings  # the self-colliding variant has a cylinder-box pair


def test_solver_and_integrator_are_checked(tmp_path):
    p = write(tmp_path, *CHAIN[:2], CHAIN[5])
    cfg = ConversionConfig(solver="PGS", integrator="implicit", jacobian="dense")
    lines = convert(p, cfg).report["mjx"]
    assert "MJX-JAX and MuJoCo Warp: unsupported: solver mjSOL_PGS" in lines
    assert "MJX-JAX: unsupported: integrator mjINT_IMPLICIT" in lines
    assert "MuJoCo Warp: unsupported: integrator mjINT_IMPLICIT" in lines
    assert len(lines) == 3  # dense is fine below 60 dofs
