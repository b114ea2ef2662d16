"""The PyBullet copy of the scorpion (``bench/pybullet_engine.py``): its joint map and reset.

With MuJoCo 4.1 the map from MJCF joints to PyBullet joints came out empty (an enum compared
against ``numpy.int32``), so ``reset`` moved only the base and every leg joint kept the angle and
speed of the previous run. These tests fail on that code.
"""

import importlib.util

import numpy as np
import pytest

pytestmark = [
    pytest.mark.skipif(importlib.util.find_spec("pybullet") is None, reason="needs pybullet"),
    pytest.mark.timeout(120),
]


def test_joint_map_covers_every_mjcf_hinge():
    import mujoco

    from scorpion_mjx.bench.pybullet_engine import mjcf_facts
    from scorpion_mjx.paths import scene_path

    m = mujoco.MjModel.from_xml_path(str(scene_path()))
    facts = mjcf_facts()
    assert len(facts["hinge_qposadr"]) == m.njnt - 1 == m.nq - 7  # every joint but the free one
    assert sorted(facts["hinge_qposadr"].values()) == list(range(7, m.nq))


def test_reset_restores_every_leg_joint_after_a_run():
    import mujoco

    from scorpion_mjx.bench.pybullet_engine import BulletScorpion
    from scorpion_mjx.paths import scene_path

    m = mujoco.MjModel.from_xml_path(str(scene_path()))
    home = m.key_qpos[0].copy()
    sim = BulletScorpion()
    try:
        p = sim.p
        ctrl = np.zeros(m.nu)
        ctrl[:2] = (3.5, -3.5)  # turn in place: every leg joint moves
        sim.reset(home)
        for _ in range(5):
            sim.step(ctrl, substeps=15)
        hinges = sim.facts["hinge_qposadr"]
        moved = max(
            abs(p.getJointState(sim.robot, sim.joint_index[n], sim.client)[0] - home[a])
            for n, a in hinges.items()
        )
        assert moved > 0.1  # the run left the legs somewhere else
        sim.reset(home)
        for name, adr in hinges.items():
            angle, speed = p.getJointState(sim.robot, sim.joint_index[name], sim.client)[:2]
            assert angle == pytest.approx(home[adr], abs=1e-9), name
            assert speed == 0.0, name
        assert sim.loop_gaps().max() < 1e-6  # the home pose closes every loop
    finally:
        sim.close()


def test_a_model_joint_missing_from_the_urdf_is_a_clear_error():
    from scorpion_mjx.bench.pybullet_engine import BulletScorpion, mjcf_facts

    facts = mjcf_facts()
    facts["hinge_qposadr"] = {**facts["hinge_qposadr"], "no_such_joint": 7}
    with pytest.raises(ValueError, match="no_such_joint"):
        BulletScorpion(facts=facts)
