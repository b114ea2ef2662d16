"""PyBullet as the second referee (``evaluation/bullet_replay.py``): the protocol on a couple
of starts, the state it hands to the task math, and each scenario it mirrors.

Cheap by design: PyBullet steps the scorpion at ~4 ms per 1/150 s step here, so every test
runs at most a few dozen control steps.
"""

from __future__ import annotations

import importlib.util

import mujoco
import numpy as np
import pytest

from scorpion_mjx import scenarios, task

pytestmark = [
    pytest.mark.skipif(importlib.util.find_spec("pybullet") is None, reason="needs pybullet"),
    pytest.mark.timeout(300),
]


def bullet_env(scenario=None, **kw):
    from scorpion_mjx.evaluation.bullet_replay import BulletReplayEnv

    return BulletReplayEnv(scenario=scenario, **kw)


def test_protocol_in_pybullet_on_two_starts():
    """Same starts as C MuJoCo; finite traces; loop gaps reported per run and overall."""
    from scorpion_mjx.evaluation import protocols
    from scorpion_mjx.evaluation.controllers import HeadingController

    cfg = task.TaskConfig()
    ctl = HeadingController(cfg)
    kw = dict(runs=2, steps=8, seed=3, progress=False, workers=1)
    res_b, roll_b = protocols.random_starts("pybullet", None, cfg, ctl, **kw)
    res_m, roll_m = protocols.random_starts("mujoco", None, cfg, ctl, **kw)
    np.testing.assert_allclose(roll_b.xy_cm[:, 0], roll_m.xy_cm[:, 0])  # the same starts
    np.testing.assert_allclose(roll_b.yaw[:, 0], roll_m.yaw[:, 0], atol=1e-9)
    assert np.all(np.isfinite(roll_b.dist_cm))
    assert res_b["invalid_physics_runs"] == 0
    for row in res_b["per_run"]:
        assert 0 <= row["loop_gap_mean_mm"] <= row["loop_gap_max_mm"] < 20
    assert res_b["loop_gap_max_mm"] == max(r["loop_gap_max_mm"] for r in res_b["per_run"])
    assert "loop_gap_max_mm" not in res_m
    # 0.8 s of the same commands: both engines move the robot by a similar amount.
    moved_b = np.linalg.norm(roll_b.xy_cm[:, -1] - roll_b.xy_cm[:, 0], axis=-1)
    moved_m = np.linalg.norm(roll_m.xy_cm[:, -1] - roll_m.xy_cm[:, 0], axis=-1)
    assert np.all(np.abs(moved_b - moved_m) < 3.0), (moved_b, moved_m)


def test_the_task_reads_pybullets_state():
    """After steps, MjData holds PyBullet's base link pose and joint angles, and the
    observation is task.observation of that pose."""
    env = bullet_env()
    try:
        p, sim = env.sim.p, env.sim
        env.reset(start_xy_cm=(20.0, -30.0), yaw=0.7)
        for _ in range(3):
            obs, _, done, info = env.step([1.0, 0.5, 0.2])
        assert not done
        pos, orn = p.getBasePositionAndOrientation(sim.robot, physicsClientId=sim.client)
        com_local = p.getDynamicsInfo(sim.robot, -1, physicsClientId=sim.client)[3]
        rot = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
        np.testing.assert_allclose(env.base_pos_m, np.array(pos) - rot @ com_local, atol=1e-9)
        w, x, y, z = env.base_quat
        np.testing.assert_allclose(np.abs(np.dot([x, y, z, w], orn)), 1.0, atol=1e-9)
        for name, adr in sim.facts["hinge_qposadr"].items():
            angle = p.getJointState(sim.robot, sim.joint_index[name], sim.client)[0]
            assert env.data.qpos[adr] == pytest.approx(angle), name
        want = task.observation(env.base_pos_m, env.base_quat, env.target_cm, env.cfg, np)
        np.testing.assert_allclose(obs, want)
        assert info["distance_cm"] == pytest.approx(np.hypot(*env.base_xy_cm))
        assert env.time == pytest.approx(0.3)
    finally:
        env.close()


def test_friction_is_the_combined_coefficient():
    """Bullet multiplies two bodies' frictions: the floor gets 1, each link MuJoCo's max."""
    env = bullet_env(scenarios.Friction(mu=0.3))
    try:
        p, sim = env.sim.p, env.sim
        for ground in env._ground_bodies:
            assert p.getDynamicsInfo(ground, -1, physicsClientId=sim.client)[1] == 1.0
        for name in ("base", "left_leg0", "right_leg3", "stinger"):
            li = sim.link_index[name]
            mu = p.getDynamicsInfo(sim.robot, li, physicsClientId=sim.client)[1]
            assert mu == pytest.approx(0.3), name
    finally:
        env.close()


def test_payload_adds_the_same_mass_at_the_same_place():
    nominal, loaded = (
        bullet_env(),
        bullet_env(scenarios.Payload(mass_kg=0.4, pos_m=(0.05, 0, 0.03))),
    )
    try:
        for env in (nominal, loaded):
            p, sim = env.sim.p, env.sim
            masses = [
                p.getDynamicsInfo(sim.robot, li, physicsClientId=sim.client)[0]
                for li in range(-1, p.getNumJoints(sim.robot, physicsClientId=sim.client))
            ]
            assert sum(masses) == pytest.approx(float(env.model.body_mass.sum()))
        assert loaded.payload_kg == pytest.approx(0.4)
        li = loaded.sim.link_index["scenario_payload"]
        xyz = loaded.sim.p.getJointInfo(loaded.sim.robot, li, physicsClientId=loaded.sim.client)[14]
        # The parent frame is the base's inertial frame (COM at x = 0.02 m in the URDF).
        np.testing.assert_allclose(np.array(xyz) + [0.02, 0, 0], [0.05, 0, 0.03], atol=1e-6)
    finally:
        nominal.close()
        loaded.close()


def test_lost_foot_stops_touching_the_floor():
    env = bullet_env(scenarios.LostFoot(legs=("left_leg1",)))
    try:
        p, sim = env.sim.p, env.sim
        env.reset(start_xy_cm=(0.0, 0.0), yaw=0.0)
        touched = {}
        for _ in range(10):
            env.step([1.0, 1.0, 0.0])
            for ground in env._ground_bodies:
                for c in p.getContactPoints(sim.robot, ground, physicsClientId=sim.client):
                    touched[c[3]] = True
        assert sim.link_index["left_leg1"] not in touched
        assert sim.link_index["left_leg0"] in touched and sim.link_index["right_leg1"] in touched
    finally:
        env.close()


def test_weak_motor_slope_and_latency_reach_pybullet():
    s = scenarios.WeakMotor(side="left", factor=0.5) + scenarios.Slope(degrees=10, direction="up")
    env = bullet_env(s + scenarios.ActionLatency(steps=1))
    try:
        acts = {a.name: a for _, a in env.sim.actuators}
        assert acts["motor_left"].gain == pytest.approx(0.5)
        assert acts["motor_left"].force == pytest.approx(0.5)
        assert acts["motor_right"].gain == pytest.approx(1.0)
        env.reset(start_xy_cm=(50.0, 0.0), yaw=0.0)  # uphill towards the target at -x
        g = env.sim.p.getPhysicsEngineParameters(physicsClientId=env.sim.client)
        gravity = [g["gravityAccelerationX"], g["gravityAccelerationY"], g["gravityAccelerationZ"]]
        np.testing.assert_allclose(gravity, env.model.opt.gravity, atol=1e-6)
        assert gravity[0] > 1.0  # uphill towards -x: gravity pulls to +x
        env.step([1.0, 1.0, 0.0])
        np.testing.assert_allclose(env.data.ctrl[:2], 0.0)  # a step late: still neutral
        env.step([1.0, 1.0, 0.0])
        np.testing.assert_allclose(env.data.ctrl[:2], 3.5)
    finally:
        env.close()


@pytest.mark.parametrize("kind", ["rough", "steps"])
def test_terrain_has_the_same_heights(kind):
    env = bullet_env(kind)
    try:
        m, d = env.model, env.data
        mujoco.mj_forward(m, d)
        p, cid = env.sim.p, env.sim.client
        rng = np.random.default_rng(0)
        geomgroup = np.array([1, 0, 0, 0, 0, 0], np.uint8)
        for x, y in rng.uniform(-0.9, 0.9, size=(12, 2)):
            gid = np.zeros(1, np.int32)
            top = np.array([x, y, 0.5])
            dist = mujoco.mj_ray(m, d, top, np.array([0, 0, -1.0]), geomgroup, 1, -1, gid)
            hit = p.rayTest([x, y, 0.5], [x, y, -0.5], physicsClientId=cid)[0]
            assert hit[0] == env._ground_bodies[-1]  # the heightfield
            assert hit[3][2] == pytest.approx(0.5 - dist, abs=1e-5), (x, y)
        # past the patch's edge (+-1.5 m) both have the floor plane, under the terrain
        for x, y in ((1.8, 0.2), (-0.3, -2.0)):
            gid = np.zeros(1, np.int32)
            dist = mujoco.mj_ray(m, d, np.array([x, y, 0.5]), np.array([0, 0, -1.0]), geomgroup,
                                 1, -1, gid)  # fmt: skip
            hit = p.rayTest([x, y, 0.5], [x, y, -0.5], physicsClientId=cid)[0]
            assert gid[0] == env.robot.floor_geom and hit[0] == env._ground_bodies[0]
            assert hit[3][2] == pytest.approx(0.5 - dist, abs=1e-5)
            assert hit[3][2] < -0.015
    finally:
        env.close()


def test_leg_tolerance_moves_the_loop_pivots():
    env = bullet_env(scenarios.LegTolerance(mm=1.0))
    try:
        env.reset(start_xy_cm=(0.0, 0.0), yaw=0.0)
        gaps = env.sim.loop_gaps()
        assert 1e-4 < gaps.max() <= 1.5e-3  # the built-in mismatch, up to sqrt(2) mm
    finally:
        env.close()


def test_a_field_pybullet_does_not_mirror_is_a_clear_error(monkeypatch):
    from scorpion_mjx.evaluation import bullet_replay as br

    monkeypatch.setattr(br, "MIRRORED_FIELDS", frozenset({"opt.gravity"}))
    with pytest.raises(br.BulletScenarioError, match=r"friction\(mu=0.5\).*geom_friction"):
        bullet_env(scenarios.Friction(mu=0.5))


def test_settings_sweep_runs_the_gait_check_in_both_engines():
    from scorpion_mjx.evaluation.bullet_replay import BulletSettings, settings_sweep

    res = settings_sweep({"paper": BulletSettings()}, seconds=0.6)
    assert list(res) == ["C MuJoCo", "paper"]
    assert res["paper"]["settings"]["solver_iterations"] == 100
    for r in res.values():
        assert r["walk"]["speed_cm_s"] > 2.0 and r["walk"]["completed"]
        assert r["turn"]["yaw_rate_rad_s"] > 0.1  # left back, right forward: turns left
        assert 0 < r["walk"]["loop_gap_max_mm"] < 10
        assert r["cpu_s_per_sim_s"] > 0
