"""The task math (scorpion_mjx.task) gives the paper's values, identically in NumPy and JAX."""

from __future__ import annotations

import math

import jax.numpy as jnp
import numpy as np
import pytest

from scorpion_mjx import task

CFG = task.TaskConfig()


def test_action_scaling_matches_the_paper():
    ctrl = task.action_to_controls(np.array([[1.0, -1.0, 1.0], [0.0, 0.5, -1.0]]), CFG, np)
    np.testing.assert_allclose(ctrl[0], [3.5, -3.5, 0.26])
    np.testing.assert_allclose(ctrl[1], [0.0, 1.75, -0.47])


def test_bad_actions_are_zeroed_clipped_and_counted():
    clean, bad = task.sanitize_action(np.array([np.nan, 3.0, -np.inf]), np)
    np.testing.assert_array_equal(clean, [0.0, 1.0, 0.0])
    assert bad == 2


def test_reward_is_minus_2e3_per_cm_in_the_shifted_frame():
    pos = np.array([0.30, -0.40, 0.1])  # metres: 50 cm from the origin
    assert task.reward(pos, np.zeros(2), CFG, np) == pytest.approx(-0.1)
    assert task.reward(pos, np.array([30.0, -40.0]), CFG, np) == pytest.approx(0.0)


def test_inside_bonus_is_off_by_default_and_added_only_inside_its_radius():
    cfg = task.TaskConfig(reward_inside_bonus=0.02, reward_inside_cm=5.0)
    target = np.zeros(2)
    pos = np.array([[0.03, -0.04, 0.1], [0.0299, -0.0399, 0.1], [0.0, 0.0, 0.1]])  # 5, <5, 0 cm
    dist = task.distance_cm(pos, target, np)
    paper = task.reward(pos, target, CFG, np)
    np.testing.assert_allclose(paper, -2e-3 * dist)
    np.testing.assert_allclose(task.reward(pos, target, cfg, np), paper + [0.0, 0.02, 0.02])
    np.testing.assert_allclose(
        np.asarray(task.reward(jnp.asarray(pos), jnp.asarray(target), cfg, jnp)),
        paper + [0.0, 0.02, 0.02],
        rtol=1e-5,
    )


def test_inside_action_cost_is_off_by_default_and_charges_motor_effort_only_inside():
    cfg = task.TaskConfig(reward_inside_action=0.05, reward_inside_cm=5.0)
    target = np.zeros(2)
    pos = np.array([[0.03, -0.04, 0.1], [0.0299, -0.0399, 0.1], [0.0, 0.0, 0.1]])  # 5, <5, 0 cm
    action = np.array([[1.0, -1.0, 0.5], [0.2, -0.1, 1.0], [0.0, 0.0, -1.0]])
    paper = task.reward(pos, target, CFG, np)
    np.testing.assert_allclose(task.reward(pos, target, CFG, np, action=action), paper)
    # outside: nothing; inside: 0.05 * (|M_L| + |M_R|), the tail not counted
    expected = paper - [0.0, 0.05 * 0.3, 0.0]
    np.testing.assert_allclose(task.reward(pos, target, cfg, np, action=action), expected)
    np.testing.assert_allclose(
        np.asarray(
            task.reward(jnp.asarray(pos), jnp.asarray(target), cfg, jnp, jnp.asarray(action))
        ),
        expected,
        rtol=1e-5,
    )
    with pytest.raises(ValueError, match="needs the action"):
        task.reward(pos, target, cfg, np)
    with pytest.raises(ValueError, match="last axis"):
        task.reward(pos, target, cfg, np, action=action[:, :2])


@pytest.mark.parametrize("value", [-0.01, float("nan"), float("inf")])
def test_inside_action_cost_rejects_a_negative_or_non_finite_weight(value):
    with pytest.raises(ValueError, match="reward_inside_action"):
        task.TaskConfig(reward_inside_action=value)


@pytest.mark.parametrize("values", [{"reward_inside_bonus": -0.1}, {"reward_inside_cm": 0.0}])
def test_inside_bonus_rejects_a_negative_bonus_or_an_empty_radius(values):
    with pytest.raises(ValueError, match="reward_inside"):
        task.TaskConfig(**values)


def test_observation_is_position_over_100_and_rpy():
    yaw = 0.7
    quat = task.yaw_to_quat(np.array(yaw), np)
    obs = task.observation(np.array([0.5, -0.2, 0.1]), quat, np.array([10.0, 10.0]), CFG, np)
    np.testing.assert_allclose(obs, [0.4, -0.3, 0.0, 0.0, yaw], atol=1e-12)


@pytest.mark.parametrize("kind", task.OBSERVATION_KINDS)
def test_numpy_and_jax_agree(kind):
    cfg = task.TaskConfig(observation=kind)
    rng = np.random.default_rng(0)
    pos = rng.uniform(-1, 1, (16, 3))
    q = rng.normal(size=(16, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    target = rng.uniform(-50, 50, (16, 2))
    cranks = rng.uniform(-3.5, 3.5, (16, 2))
    a = task.observation(pos, q, target, cfg, np, crank_speed=cranks)
    b = task.observation(
        jnp.asarray(pos), jnp.asarray(q), jnp.asarray(target), cfg, jnp, jnp.asarray(cranks)
    )
    assert a.shape == (16, cfg.observation_size)
    np.testing.assert_allclose(a, np.asarray(b), atol=1e-5)
    np.testing.assert_allclose(
        task.reward(pos, target, cfg, np), np.asarray(task.reward(pos, target, cfg, jnp)), rtol=1e-5
    )


@pytest.mark.parametrize("kind", ["body_frame", "heading_frame"])
def test_body_frame_observation_points_at_the_target(kind):
    cfg = task.TaskConfig(observation=kind)
    # facing +y at the origin; the target at (0, 50) cm is straight ahead
    obs = task.observation(
        np.zeros(3), task.yaw_to_quat(np.array(math.pi / 2), np), np.array([0.0, 50.0]), cfg, np
    )
    np.testing.assert_allclose(obs[:2], [0.5, 0.0], atol=1e-12)
    # a target on the left (-x seen facing +y) has a positive left coordinate
    obs = task.observation(
        np.zeros(3), task.yaw_to_quat(np.array(math.pi / 2), np), np.array([-30.0, 0.0]), cfg, np
    )
    np.testing.assert_allclose(obs[:2], [0.0, 0.3], atol=1e-12)


def test_heading_frame_observation_is_invariant_to_rotating_the_scene():
    """Rotating base, heading and waypoint together about z leaves the observation unchanged."""
    cfg = task.TaskConfig(observation="heading_frame")
    rng = np.random.default_rng(3)
    pos = np.concatenate([rng.uniform(-1, 1, (32, 2)), np.full((32, 1), 0.1)], axis=1)
    yaw = rng.uniform(-math.pi, math.pi, 32)
    target = rng.uniform(-80, 80, (32, 2))
    obs = task.observation(pos, task.yaw_to_quat(yaw, np), target, cfg, np)
    for turn in (0.4, 2.5, -1.9):
        c, s = math.cos(turn), math.sin(turn)
        rot = np.array([[c, -s], [s, c]])
        pos_r = np.concatenate([pos[:, :2] @ rot.T, pos[:, 2:]], axis=1)
        yaw_r = np.angle(np.exp(1j * (yaw + turn)))
        obs_r = task.observation(pos_r, task.yaw_to_quat(yaw_r, np), target @ rot.T, cfg, np)
        np.testing.assert_allclose(obs_r, obs, atol=1e-9)
    assert obs.shape == (32, 4)


def test_start_distribution_covers_the_arena():
    u = np.random.default_rng(1).uniform(size=(20000, 3))
    xy, yaw = task.start_pose(u, CFG, np)
    assert xy.min() >= -100 and xy.max() <= 100 and xy.min() < -99 and xy.max() > 99
    assert yaw.min() >= -math.pi and yaw.max() <= math.pi and abs(yaw.mean()) < 0.05


def test_quat_to_rpy_roundtrip():
    from scipy.spatial.transform import Rotation

    rpy = np.array([0.3, -0.4, 2.5])
    x, y, z, w = Rotation.from_euler("xyz", rpy).as_quat()  # extrinsic xyz == ZYX intrinsic
    np.testing.assert_allclose(task.quat_to_rpy(np.array([w, x, y, z]), np), rpy, atol=1e-12)


def test_termination_is_never_worth_it():
    # ending on invalid physics at any step costs more than the worst continuation
    for steps_before in (0, 100, 499):
        penalty = task.termination_penalty(steps_before, CFG, np)
        remaining = CFG.episode_steps - steps_before
        worst_continuation = remaining * CFG.reward_per_cm * 2 * math.sqrt(2) * 100
        assert penalty < worst_continuation < 0
    # past the episode length (1000-step evaluations) the step itself is still charged
    assert task.termination_penalty(800, CFG, np) == pytest.approx(-2e-3 * 600)


def test_flipped_and_nan_states_are_invalid():
    q_up = np.array([1.0, 0, 0, 0])
    q_down = np.array([0.0, 1.0, 0, 0])
    qpos = np.zeros(7)
    assert not task.invalid_physics(qpos, np.zeros(6), q_up, CFG, np)
    assert task.invalid_physics(qpos, np.zeros(6), q_down, CFG, np)
    assert task.invalid_physics(qpos, np.full(6, np.nan), q_up, CFG, np)


def test_the_crank_observation_needs_the_crank_speeds():
    cfg = task.TaskConfig(observation="heading_frame_cranks")
    assert cfg.uses_crank_speeds and not CFG.uses_crank_speeds
    pose = (np.zeros(3), task.yaw_to_quat(np.array(0.3), np), np.array([20.0, 0.0]))
    with pytest.raises(ValueError, match="needs the cranks' speeds"):
        task.observation(*pose, cfg, np)
    with pytest.raises(ValueError, match="last axis 3 != 2"):
        task.observation(*pose, cfg, np, crank_speed=np.zeros(3))
    obs = task.observation(*pose, cfg, np, crank_speed=np.array([1.75, -3.5]))
    np.testing.assert_allclose(obs[4:], [0.5, -1.0])
    plain = task.TaskConfig(observation="heading_frame")
    np.testing.assert_allclose(obs[:4], task.observation(*pose, plain, np))


def test_config_rejects_unknown_values():
    with pytest.raises(ValueError, match="observation"):
        task.TaskConfig(observation="pixels")
    with pytest.raises(ValueError, match="unknown TaskConfig keys"):
        task.TaskConfig.from_dict({"arena": 3})


def _expected_by_name(pos_m, quat, target_cm, cfg, cranks):
    """Each observation field's value computed from its stated meaning, independently."""
    rel = (pos_m[:2] * 100.0 - target_cm) / cfg.obs_position_scale_cm
    roll, pitch, yaw = task.quat_to_rpy(quat, np)
    heading = np.array([math.cos(yaw), math.sin(yaw)])
    left = np.array([-math.sin(yaw), math.cos(yaw)])
    return {
        "base_rel_x": rel[0],
        "base_rel_y": rel[1],
        "target_forward": -rel @ heading,
        "target_left": -rel @ left,
        "roll": roll,
        "pitch": pitch,
        "yaw": yaw,
        "sin_yaw": math.sin(yaw),
        "cos_yaw": math.cos(yaw),
        "crank_speed_left": cranks[0] / cfg.motor_speed_scale,
        "crank_speed_right": cranks[1] / cfg.motor_speed_scale,
    }


@pytest.mark.parametrize("kind", task.OBSERVATION_KINDS)
def test_observation_fields_name_what_observation_computes(kind):
    cfg = task.TaskConfig(observation=kind, obs_position_scale_cm=80.0)
    rng = np.random.default_rng(4)
    fields = task.observation_fields(cfg)
    assert len(fields) == cfg.observation_size
    assert len({f.name for f in fields}) == len(fields)
    assert all(f.unit and f.meaning for f in fields)
    for _ in range(5):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        pos, target = rng.uniform(-1, 1, 3), rng.uniform(-100, 100, 2)
        cranks = rng.uniform(-3.5, 3.5, 2)
        obs = task.observation(pos, q, target, cfg, np, crank_speed=cranks)
        want = _expected_by_name(pos, q, target, cfg, cranks)
        np.testing.assert_allclose(obs, [want[f.name] for f in fields], atol=1e-12)
    pos_fields = [f for f in fields if f.unit.endswith("cm")]
    assert pos_fields and all(f.unit == "80 cm" for f in pos_fields)


def test_action_fields_state_action_to_controls_scaling():
    cfg = task.TaskConfig(motor_speed_scale=2.0, tail_scale=0.5, tail_offset=0.1)
    fields = task.action_fields(cfg)
    assert tuple(f.actuator for f in fields) == task.POLICY_ACTUATORS
    a = np.random.default_rng(5).uniform(-1, 1, (20, cfg.action_size))
    scale = np.array([f.scale for f in fields])
    offset = np.array([f.offset for f in fields])
    np.testing.assert_allclose(task.action_to_controls(a, cfg, np), a * scale + offset)
    assert task.action_fields(CFG)[2].control_range == pytest.approx((-0.47, 0.26))
