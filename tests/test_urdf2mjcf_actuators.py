"""Transmissions -> actuators, mimic -> joint equality, joint defaults / overrides, contacts."""

from __future__ import annotations

import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from scorpion_mjx.urdf2mjcf import ConversionConfig, URDFConversionError, convert

LINK = """  <link name="{n}">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.2"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="5e-5"/></inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.02 0.02 0.1"/></geometry></collision>
  </link>
"""
JOINT = """  <joint name="{n}" type="{t}">
    <parent link="{p}"/><child link="{c}"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    {extra}
  </joint>
"""


def trans(name, joint, iface, actuator=None, reduction=None, iface_on_actuator=False):
    act = actuator or f"{name}_act"
    red = f"<mechanicalReduction>{reduction}</mechanicalReduction>" if reduction else ""
    hw = f"<hardwareInterface>{iface}</hardwareInterface>"
    jhw, ahw = ("", hw) if iface_on_actuator else (hw, "")
    return (
        f'  <transmission name="{name}"><type>transmission_interface/SimpleTransmission</type>'
        f'<joint name="{joint}">{jhw}</joint><actuator name="{act}">{ahw}{red}</actuator>'
        "</transmission>\n"
    )


def robot(transmissions: str = "", mimic: str = "", joint_extra: dict | None = None) -> str:
    extra = {
        "j_vel": '<limit effort="2" velocity="3.5"/>',
        "j_pos": '<limit lower="-0.47" upper="0.26" effort="1.5" velocity="5"/>',
        "j_eff": '<limit lower="-1" upper="1" effort="4" velocity="5"/>',
        "j_mim": f'<limit lower="-2" upper="2" effort="1" velocity="1"/>{mimic}',
    }
    extra.update(joint_extra or {})
    types = {"j_vel": "continuous", "j_pos": "revolute", "j_eff": "revolute", "j_mim": "revolute"}
    parts = ['<?xml version="1.0"?>\n<robot name="act">\n', LINK.format(n="base")]
    for i, j in enumerate(types):
        parts.append(LINK.format(n=f"l{i}"))
        parts.append(JOINT.format(n=j, t=types[j], p="base", c=f"l{i}", extra=extra[j]))
    parts.append(transmissions)
    parts.append("</robot>\n")
    return "".join(parts)


STANDARD = (
    trans("t1", "j_vel", "hardware_interface/VelocityJointInterface", "motor_left")
    + trans("t2", "j_pos", "hardware_interface/PositionJointInterface", "tail")
    + trans("t3", "j_eff", "EffortJointInterface", "effort_motor", reduction=2.5)
)


def convert_text(tmp_path: Path, text: str, **cfg):
    p = tmp_path / "r.urdf"
    p.write_text(text)
    return convert(p, ConversionConfig(free_joint=False, **cfg))


def test_transmissions_become_actuators(tmp_path):
    res = convert_text(tmp_path, robot(STANDARD))
    m = res.compile()
    assert [m.actuator(i).name for i in range(m.nu)] == ["motor_left", "tail", "effort_motor"]
    assert res.report["actuators"] == {
        "motor_left": "velocity",
        "tail": "position",
        "effort_motor": "motor",
    }
    vel, pos, eff = (m.actuator(n) for n in ("motor_left", "tail", "effort_motor"))
    # velocity: ctrlrange = +-limit.velocity, forcerange = +-effort, gain kv (default 1)
    np.testing.assert_allclose(vel.ctrlrange, [-3.5, 3.5])
    np.testing.assert_allclose(vel.forcerange, [-2, 2])
    assert vel.forcelimited[0] and vel.ctrllimited[0]
    assert vel.gainprm[0] == pytest.approx(1.0) and vel.biasprm[2] == pytest.approx(-1.0)
    assert m.joint(vel.trnid[0]).name == "j_vel"
    # position: ctrlrange = joint range, forcerange = +-effort, kp default 10
    np.testing.assert_allclose(pos.ctrlrange, [-0.47, 0.26])
    np.testing.assert_allclose(pos.forcerange, [-1.5, 1.5])
    assert pos.gainprm[0] == pytest.approx(10.0) and pos.biasprm[1] == pytest.approx(-10.0)
    # effort: motor, gear = reduction, ctrlrange = +-effort
    np.testing.assert_allclose(eff.ctrlrange, [-4, 4])
    assert eff.gear[0] == pytest.approx(2.5)
    assert not eff.forcelimited[0]


def test_actuator_gains_by_type_glob_and_name(tmp_path):
    gains = {
        "velocity": {"kv": 2.0},
        "position": {"kp": 5.0, "kv": 0.1},
        "motor_*": {"kv": 3.0},
        "tail": {"kp": 7.0},
    }
    m = convert_text(tmp_path, robot(STANDARD), actuator_gains=gains).compile()
    vel, pos = m.actuator("motor_left"), m.actuator("tail")
    assert vel.gainprm[0] == pytest.approx(3.0)  # glob beats type
    assert pos.gainprm[0] == pytest.approx(7.0)  # name beats type
    assert pos.biasprm[2] == pytest.approx(-0.1)  # kv from the type entry


@pytest.mark.parametrize(
    "iface",
    [
        "hardware_interface/VelocityJointInterface",
        "VelocityJointInterface",
        "velocity",
        "hardware_interface/velocity",
    ],
)
def test_interface_spellings(tmp_path, iface):
    res = convert_text(tmp_path, robot(trans("t", "j_vel", iface, "m")))
    assert res.report["actuators"] == {"m": "velocity"}


def test_interface_on_the_actuator_element_is_accepted(tmp_path):
    t = trans("t", "j_pos", "PositionJointInterface", "p", iface_on_actuator=True)
    assert convert_text(tmp_path, robot(t)).report["actuators"] == {"p": "position"}


@pytest.mark.parametrize(
    "tx, extra, match",
    [
        (trans("t", "nope", "velocity"), None, r"transmission 't' refers to unknown joint 'nope'"),
        (
            trans("t", "j_vel", "hardware_interface/TorqueJointInterface"),
            None,
            r"transmission 't' has unknown hardware interface 'hardware_interface/Torque",
        ),
        (
            trans("t", "j_vel", "velocity"),
            {"j_vel": '<limit effort="2"/>'},
            r"transmission 't' \(joint 'j_vel'\).*<limit velocity",
        ),
        (
            trans("t", "j_vel", "velocity"),
            {"j_vel": ""},
            r"transmission 't' \(joint 'j_vel'\).*positive <limit velocity",
        ),
        (
            trans("t", "j_vel", "position"),
            None,
            r"transmission 't'.*position actuator needs a joint with limits",
        ),
        (
            trans("t", "j_pos", "effort"),
            {"j_pos": '<limit lower="-1" upper="1" effort="0" velocity="1"/>'},
            r"transmission 't'.*<limit effort",
        ),
        (
            trans("a", "j_vel", "velocity", "same") + trans("b", "j_pos", "position", "same"),
            None,
            r"transmission 'b': duplicate actuator name 'same'",
        ),
        (
            '  <transmission name="t"><joint name="j_vel"/><actuator name="x"/></transmission>\n',
            None,
            r"transmission 't' has no <hardwareInterface>",
        ),
        (
            '  <transmission name="t"><joint name="j_vel"><hardwareInterface>velocity'
            '</hardwareInterface></joint><joint name="j_pos"/><actuator name="x"/>'
            "</transmission>\n",
            None,
            r"transmission 't' has 2 <joint> elements; only single-joint",
        ),
        (
            trans("t", "j_vel", "hardware_interface/JointStateInterface"),
            None,
            r"transmission 't' has unknown hardware interface .*JointStateInterface",
        ),
        (
            trans("t", "j_vel", "velocity", reduction="${reduction}"),
            None,
            r"transmission 't' <mechanicalReduction> '\$\{reduction\}' is not a number",
        ),
    ],
)
def test_unmappable_transmission_is_skipped_with_a_warning(tmp_path, tx, extra, match):
    """MuJoCo's import ignores transmissions; the converter maps those it can and, by default,
    skips each other one with a warning naming it. Strict mode refuses the file instead."""
    res = convert_text(tmp_path, robot(tx, joint_extra=extra))
    hits = [w for w in res.report["warnings"] if re.search(match, w)]
    assert len(hits) == 1 and hits[0].endswith("skipped: no actuator for it"), res.report
    assert len(res.report["actuators"]) == tx.count("<transmission") - 1
    res.compile()
    with pytest.raises(URDFConversionError, match=match):
        convert_text(tmp_path, robot(tx, joint_extra=extra), strict=True)


def test_mimic_becomes_joint_equality(tmp_path):
    res = convert_text(tmp_path, robot(mimic='<mimic joint="j_pos" multiplier="-2" offset="0.1"/>'))
    m = res.compile()
    assert m.neq == 1 and m.eq_type[0] == mujoco.mjtEq.mjEQ_JOINT
    assert m.eq(0).name == "j_mim_mimic"
    assert m.joint(m.eq_obj1id[0]).name == "j_mim"
    assert m.joint(m.eq_obj2id[0]).name == "j_pos"
    np.testing.assert_allclose(m.eq_data[0][:5], [0.1, -2, 0, 0, 0])
    # simulate: the mimic relation holds
    d = mujoco.MjData(m)
    d.qpos[m.joint("j_pos").qposadr[0]] = 0.2
    for _ in range(500):
        mujoco.mj_step(m, d)
    q_pos = d.qpos[m.joint("j_pos").qposadr[0]]
    q_mim = d.qpos[m.joint("j_mim").qposadr[0]]
    assert q_mim == pytest.approx(0.1 - 2 * q_pos, abs=2e-3)


def test_mimic_defaults_and_unknown_target(tmp_path):
    m = convert_text(tmp_path, robot(mimic='<mimic joint="j_pos"/>')).compile()
    np.testing.assert_allclose(m.eq_data[0][:2], [0, 1])
    # an unknown target: ignored with a warning, as MuJoCo's import does; strict refuses it
    res = convert_text(tmp_path, robot(mimic='<mimic joint="ghost"/>'))
    assert res.compile().neq == 0
    assert any("<mimic> refers to unknown joint 'ghost'" in w for w in res.report["warnings"])
    with pytest.raises(URDFConversionError, match=r"joint 'j_mim' <mimic> refers to unknown joint"):
        convert_text(tmp_path, robot(mimic='<mimic joint="ghost"/>'), strict=True)


def test_joint_defaults_dynamics_and_overrides(tmp_path):
    extra = {
        "j_eff": '<limit lower="-1" upper="1" effort="4" velocity="5"/>'
        '<dynamics damping="0.7" friction="0.2"/>'
    }
    cfg = dict(
        joint_armature=0.01,
        joint_damping=0.05,
        joint_frictionloss=0.001,
        joint_overrides={
            "j_p*": {"armature": 0.02},
            "j_pos": {"damping": 0.3},
            "j_e*": {"damping": 9},
        },
    )
    m = convert_text(tmp_path, robot(joint_extra=extra), **cfg).compile()

    def dof(name):
        i = m.joint(name).dofadr[0]
        return m.dof_armature[i], m.dof_damping[i], m.dof_frictionloss[i]

    np.testing.assert_allclose(dof("j_vel"), [0.01, 0.05, 0.001])
    np.testing.assert_allclose(dof("j_pos"), [0.02, 0.3, 0.001])  # glob + exact name
    np.testing.assert_allclose(dof("j_eff"), [0.01, 9, 0.2])  # override beats <dynamics>
    np.testing.assert_allclose(dof("j_mim"), [0.01, 0.05, 0.001])


def test_contact_policy_floor_only(tmp_path):
    res = convert_text(
        tmp_path,
        robot(),
        floor_contact_links=("l1", "l[23]"),
        link_friction={"l3": (1.5,)},
    )
    m = res.compile()
    floor = m.geom("floor")
    assert (floor.contype[0], floor.conaffinity[0]) == (1, 0)
    for i in range(m.ngeom):
        g = m.geom(i)
        if g.name == "floor":
            continue
        body = m.body(g.bodyid[0]).name
        assert g.group[0] == 3  # collision geoms only here (no visuals in this URDF)
        want = (0, 1) if body in ("l1", "l2", "l3") else (0, 0)
        assert (g.contype[0], g.conaffinity[0]) == want, g.name
        fr = 1.5 if body == "l3" else 1.0
        assert g.friction[0] == pytest.approx(fr)
    # robot geoms can touch the floor but never each other
    for i in range(m.ngeom):
        for k in range(m.ngeom):
            gi, gk = m.geom(i), m.geom(k)
            if "floor" in (gi.name, gk.name) or i == k:
                continue
            assert not (gi.contype[0] & gk.conaffinity[0] or gk.contype[0] & gi.conaffinity[0])


def test_self_collision_mode(tmp_path):
    m = convert_text(tmp_path, robot(), self_collision=True).compile()
    g = m.geom("l1_collision")
    assert (g.contype[0], g.conaffinity[0]) == (1, 1)


def test_visual_geoms_are_group2_without_contact():
    res = convert(Path(__file__).parent / "assets" / "urdf" / "arm.urdf", ConversionConfig())
    m = res.compile()
    vis = [i for i in range(m.ngeom) if m.geom_group[i] == 2]
    assert len(vis) == 3
    for i in vis:
        assert m.geom_contype[i] == 0 and m.geom_conaffinity[i] == 0
    mats = {m.material(i).name for i in range(m.nmat)}
    assert {"blue", "inline_red"} <= mats  # named + inline colours
    # the unnamed inline colour gets a deterministic name
    assert any(n.startswith("rgba_") for n in mats)
    np.testing.assert_allclose(m.material("blue").rgba, [0.1, 0.2, 0.8, 1])
    # keyframe home = q0 with the root at root_pos (auto: lowest collision geom at z = 0)
    assert m.nkey == 1 and m.key(0).name == "home"
    np.testing.assert_allclose(m.key_qpos[0][3:7], [1, 0, 0, 0])
    assert res.report["root_pos"][2] == pytest.approx(0.0, abs=1e-12)  # cylinder from z=0


def test_keep_visual_false_drops_visuals():
    path = Path(__file__).parent / "assets" / "urdf" / "arm.urdf"
    m = convert(path, ConversionConfig(keep_visual=False)).compile()
    assert not any(m.geom_group[i] == 2 for i in range(m.ngeom))
