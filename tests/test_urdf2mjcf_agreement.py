"""For tree URDFs our MJCF must agree with MuJoCo's own URDF import: bodies, joints, masses,
inertia tensors, joint axes and ranges, and world poses at q = 0 and at random q."""

from __future__ import annotations

import os
from pathlib import Path

import mujoco
import numpy as np
import pytest
from lxml import etree

from scorpion_mjx.urdf2mjcf import ConversionConfig, convert

ASSETS = Path(__file__).parent / "assets" / "urdf"
TOL = 1e-6


def mujoco_import(urdf: Path, tmp: Path) -> mujoco.MjModel:
    """MuJoCo's URDF import of a temp copy: absolute mesh paths (package:// resolved the way
    our converter does for these files), no static-body fusion, visuals dropped."""
    root = etree.parse(str(urdf)).getroot()
    for el in root.iter("mesh"):
        fn = el.get("filename")
        if fn.startswith("package://"):
            pkg, _, rest = fn[len("package://") :].partition("/")
            fn = str(urdf.parent.resolve() / pkg / rest)
        elif not os.path.isabs(fn):
            fn = str(urdf.parent.resolve() / fn)
        el.set("filename", fn)
    for tag in ("loop_joint", "transmission"):
        for el in root.findall(tag):
            root.remove(el)
    mj = etree.SubElement(root, "mujoco")
    etree.SubElement(
        mj,
        "compiler",
        fusestatic="false",
        discardvisual="true",
        balanceinertia="false",
        strippath="false",
        inertiafromgeom="false",
    )
    path = tmp / urdf.name
    path.write_bytes(etree.tostring(root))
    return mujoco.MjModel.from_xml_path(str(path))


def body_inertia(m: mujoco.MjModel, i: int) -> np.ndarray:
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, m.body_iquat[i])
    R = R.reshape(3, 3)
    return R @ np.diag(m.body_inertia[i]) @ R.T


def names(m, obj, n):
    return [mujoco.mj_id2name(m, obj, i) for i in range(n)]


def random_q(m: mujoco.MjModel, rng) -> dict[str, float]:
    out = {}
    for j in range(m.njnt):
        # ints: MuJoCo 4.1's enum == numpy.int32 is False, so `in (enum, ...)` matched nothing
        t = int(m.jnt_type[j])
        if t not in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)):
            continue
        if m.jnt_limited[j]:
            lo, hi = m.jnt_range[j]
        else:
            lo, hi = -np.pi, np.pi
        out[m.joint(j).name] = float(rng.uniform(lo, hi))
    return out


def set_q(m: mujoco.MjModel, d: mujoco.MjData, q: dict[str, float]) -> None:
    d.qpos[:] = m.qpos0
    for j in range(m.njnt):
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            a = m.jnt_qposadr[j]
            d.qpos[a : a + 7] = [0, 0, 0, 1, 0, 0, 0]
        elif m.joint(j).name in q:
            d.qpos[m.jnt_qposadr[j]] = q[m.joint(j).name]
    mujoco.mj_kinematics(m, d)


def compare(urdf: Path, tmp: Path, free_joint: bool = False) -> None:
    ref = mujoco_import(urdf, tmp)
    res = convert(urdf, ConversionConfig(free_joint=free_joint, root_pos=(0.0, 0.0, 0.0)))
    ours = res.compile(scene=False)

    B = mujoco.mjtObj.mjOBJ_BODY
    J = mujoco.mjtObj.mjOBJ_JOINT
    assert sorted(names(ours, B, ours.nbody)) == sorted(names(ref, B, ref.nbody))
    ref_j = {mujoco.mj_id2name(ref, J, i): i for i in range(ref.njnt)}
    our_j = {
        mujoco.mj_id2name(ours, J, i): i
        for i in range(ours.njnt)
        if ours.jnt_type[i] != mujoco.mjtJoint.mjJNT_FREE
    }
    if free_joint:
        assert ours.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert sorted(our_j) == sorted(ref_j)
    for name, i in ref_j.items():
        k = our_j[name]
        assert ours.jnt_type[k] == ref.jnt_type[i], name
        assert bool(ours.jnt_limited[k]) == bool(ref.jnt_limited[i]), name
        if ref.jnt_limited[i]:
            np.testing.assert_allclose(ours.jnt_range[k], ref.jnt_range[i], atol=TOL)
        assert ours.dof_damping[ours.jnt_dofadr[k]] == pytest.approx(
            ref.dof_damping[ref.jnt_dofadr[i]]
        )
        assert ours.dof_frictionloss[ours.jnt_dofadr[k]] == pytest.approx(
            ref.dof_frictionloss[ref.jnt_dofadr[i]]
        )

    for i in range(1, ref.nbody):
        name = ref.body(i).name
        k = ours.body(name).id
        assert ours.body_mass[k] == pytest.approx(ref.body_mass[i], abs=TOL), name
        if ref.body_mass[i] > 0:
            np.testing.assert_allclose(ours.body_ipos[k], ref.body_ipos[i], atol=TOL)
            np.testing.assert_allclose(body_inertia(ours, k), body_inertia(ref, i), atol=TOL)

    dr, do = mujoco.MjData(ref), mujoco.MjData(ours)
    rng = np.random.default_rng(0)
    for trial in range(6):
        q = {} if trial == 0 else random_q(ref, rng)
        set_q(ref, dr, q)
        set_q(ours, do, q)
        for i in range(1, ref.nbody):
            k = ours.body(ref.body(i).name).id
            np.testing.assert_allclose(do.xpos[k], dr.xpos[i], atol=TOL)
            np.testing.assert_allclose(do.xmat[k], dr.xmat[i], atol=TOL)
        for name, i in ref_j.items():
            k = our_j[name]
            np.testing.assert_allclose(do.xaxis[k], dr.xaxis[i], atol=TOL)
            np.testing.assert_allclose(do.xanchor[k], dr.xanchor[i], atol=TOL)


@pytest.mark.parametrize(
    "name, free",
    [("arm", False), ("tree", False), ("mesh_robot", False), ("quadruped", True)],
)
def test_own_urdfs_agree_with_mujoco_import(name, free, tmp_path):
    compare(ASSETS / f"{name}.urdf", tmp_path, free_joint=free)


PYBULLET = [
    "r2d2.urdf",
    "cartpole.urdf",
    "pendulum5.urdf",
    "pr2_gripper.urdf",
    "kuka_iiwa/model.urdf",
    "racecar/racecar.urdf",
    "quadruped/spirit40.urdf",
    "quadruped/minitaur_rainbow_dash.urdf",
    "franka_panda/panda.urdf",
]


@pytest.mark.parametrize("rel", PYBULLET)
def test_pybullet_urdfs_agree_with_mujoco_import(rel, tmp_path):
    pybullet_data = pytest.importorskip("pybullet_data")
    urdf = Path(pybullet_data.getDataPath()) / rel
    if not urdf.is_file():
        pytest.skip(f"{rel} not shipped by this pybullet_data")
    compare(urdf, tmp_path)


def test_mesh_assets_are_carried(tmp_path):
    res = convert(ASSETS / "mesh_robot.urdf", ConversionConfig(free_joint=False))
    assert sorted(res.assets) == ["body.stl", "wheel.obj"]
    m = res.compile()
    assert m.nmesh == 4  # two files, each at two scales


def test_quadruped_floats_and_stands_on_the_floor():
    res = convert(ASSETS / "quadruped.urdf", ConversionConfig(ground_clearance=0.0))
    m = res.compile()
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    assert m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert m.joint(0).name == "trunk_free"
    # the feet (spheres r = 0.02 at 0.4 m below the trunk) touch z = 0 at the home pose
    foot = [i for i in range(m.ngeom) if m.geom(i).name.endswith("_foot")]
    assert len(foot) == 4
    z = [d.geom_xpos[i][2] - m.geom_size[i][0] for i in foot]
    np.testing.assert_allclose(z, 0.0, atol=1e-9)
