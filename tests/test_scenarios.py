"""Scenarios (scorpion_mjx.scenarios): each one's effect is real and measurable, the C and MJX
models agree field by field, composition is order-independent, bad input fails clearly.

C MuJoCo and NumPy only, except the field-by-field comparison with the batched ``mjx.Model``
(no MJX stepping: ``mjx.put_model`` and the randomization are cheap).
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest
from markers import needs_warp

from scorpion_mjx import scenarios as sc
from scorpion_mjx import task
from scorpion_mjx.paths import scene_path
from scorpion_mjx.replay import ReplayEnv

pytestmark = pytest.mark.skipif(not scene_path().exists(), reason="needs the scorpion scene")


@pytest.fixture(scope="module")
def nominal() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(scene_path()))


@pytest.fixture(scope="module")
def robot(nominal) -> sc.RobotIndex:
    return sc.RobotIndex.of(nominal)


def _model(scenario) -> mujoco.MjModel:
    return sc.load_mj_model(scene_path(), scenario)


# ------------------------------------------------------------------ registry and parsing
def test_every_preset_and_kind_builds_and_loads():
    for name in sc.names():
        s = sc.get(name)
        assert isinstance(s, sc.Scenario)
        assert s.label()
    assert sc.get("friction") == sc.Friction(mu=0.3)
    assert sc.get(None) == sc.NOMINAL


def test_parse_parameters_and_composition():
    s = sc.parse("slope:degrees=10:direction=down+latency")
    assert set(p.name for p in s.parts()) == {"slope", "latency"}
    slope = next(p for p in s.parts() if p.name == "slope")
    assert slope.degrees == 10 and slope.direction == "down"
    lost = sc.parse("lost_foot:legs=left_leg0/right_leg3")
    assert lost.legs == ("left_leg0", "right_leg3")
    pay = sc.parse("payload:mass_kg=0.2:pos_m=0.05/0/0.03")
    assert pay.mass_kg == 0.2 and pay.pos_m == (0.05, 0, 0.03)
    assert [p.label() for p in sc.parse_list("friction,noise")] == [
        sc.Friction().label(),
        sc.ObservationNoise().label(),
    ]
    assert len(sc.parse_list("all")) == len(sc.PRESETS)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("frictoin", "unknown scenario 'frictoin'"),
        ("friction:nu=0.5", "unknown parameter 'nu'"),
        ("friction:mu=-1", "mu=-1 is outside"),
        ("friction:mu", "expected param=value"),
        ("slope:direction=sideways", "direction='sideways'"),
        ("friction+friction:mu=0.5", "more than one friction"),
        ("rough+steps", "more than one terrain"),
        ("latency:steps=1.5", "whole number"),
        ("payload:pos_m=0,0,0", "separate tuple items with '/'"),
        ("weak_motor:side=middle", "side='middle'"),
        ("", "empty scenario name"),
    ],
)
def test_bad_spellings_fail_clearly(text, message):
    with pytest.raises(sc.ScenarioError, match=message.replace("(", r"\(").replace(")", r"\)")):
        sc.parse(text)


def test_bad_parameters_fail_clearly(nominal):
    with pytest.raises(sc.ScenarioError, match="outside"):
        sc.Slope(degrees=45)
    with pytest.raises(sc.ScenarioError, match="outside"):
        sc.Payload(mass_kg=5.0)
    with pytest.raises(sc.ScenarioError, match="no leg named 'left_leg9'"):
        sc.apply_to_mj_model(nominal.__copy__(), sc.LostFoot(legs=("left_leg9",)))
    with pytest.raises(sc.ScenarioError, match="names a leg twice"):
        sc.LostFoot(legs=("left_leg1", "left_leg1"))
    with pytest.raises(sc.ScenarioError, match="terrain variant"):
        sc.apply_to_mj_model(nominal.__copy__(), sc.Rough())
    with pytest.raises(sc.ScenarioError, match="probability"):
        sc.Uniform(sc.Friction(), {"mu": (0.2, 1.0)}, probability=1.5)
    with pytest.raises(sc.ScenarioError, match="outside"):
        sc.Uniform(sc.Friction(), {"mu": (0.01, 1.0)})  # 0.01 is below friction's range
    with pytest.raises(sc.ScenarioError, match="not a number"):
        sc.Uniform(sc.WeakMotor(), {"side": (0, 1)})


# ------------------------------------------------------------------------ model effects
def test_friction_sets_both_sides_of_every_floor_contact(nominal, robot):
    m = _model(sc.Friction(mu=0.4))
    touched = list(robot.contact_geoms)
    assert robot.floor_geoms and len(robot.robot_geoms) >= 8
    np.testing.assert_array_equal(m.geom_friction[touched, 0], 0.4)
    others = np.setdiff1d(np.arange(m.ngeom), touched)
    np.testing.assert_array_equal(m.geom_friction[others], nominal.geom_friction[others])
    # torsional and rolling friction unchanged
    np.testing.assert_array_equal(m.geom_friction[:, 1:], nominal.geom_friction[:, 1:])
    # the friction of an actual contact (MuJoCo takes the max of the pair) is mu
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    for _ in range(30):
        mujoco.mj_step(m, d)
    assert d.ncon > 0
    assert all(d.contact[i].friction[0] == pytest.approx(0.4) for i in range(d.ncon))


def test_slope_tilts_gravity_uphill_towards_the_target():
    env = ReplayEnv(scenario=sc.Slope(degrees=10.0, direction="up", frame="target"))
    env.reset(start_xy_cm=(100.0, 0.0), yaw=0.0, target_cm=(0.0, 0.0))
    g = env.model.opt.gravity
    assert np.linalg.norm(g) == pytest.approx(9.81)
    # uphill is towards the target (-x): gravity pulls towards +x, away from it
    assert g[0] == pytest.approx(9.81 * math.sin(math.radians(10.0)))
    assert g[1] == pytest.approx(0.0, abs=1e-12)
    env.reset(start_xy_cm=(0.0, -50.0), yaw=0.0, target_cm=(0.0, 0.0))  # target along +y
    assert env.model.opt.gravity[1] == pytest.approx(-9.81 * math.sin(math.radians(10.0)))
    down = _model(sc.Slope(degrees=5.0, direction="down", frame="world", azimuth_deg=90.0))
    assert down.opt.gravity[1] == pytest.approx(9.81 * math.sin(math.radians(5.0)))


def test_payload_adds_mass_and_moves_the_centre_of_mass(nominal, robot):
    m = _model(sc.Payload(mass_kg=0.4, pos_m=(0.1, 0.0, 0.03)))
    b = robot.base_body
    assert m.body_mass[b] == pytest.approx(nominal.body_mass[b] + 0.4)
    expect = (nominal.body_mass[b] * nominal.body_ipos[b] + 0.4 * np.array([0.1, 0, 0.03])) / (
        nominal.body_mass[b] + 0.4
    )
    np.testing.assert_allclose(m.body_ipos[b], expect)
    assert np.all(m.body_inertia[b] > nominal.body_inertia[b])
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert m.body_subtreemass[0] == pytest.approx(float(nominal.body_mass.sum()) + 0.4)
    com = (m.body_mass[:, None] * d.xipos).sum(0) / m.body_mass.sum()
    np.testing.assert_allclose(d.subtree_com[0], com, atol=1e-12)


def test_lost_foot_gets_no_contact_force(robot):
    lost = "left_leg1"
    m = _model(sc.LostFoot(legs=(lost,)))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    force = {g: 0.0 for g in robot.feet.values()}
    f6 = np.zeros(6)
    for _ in range(300):  # 2 s of standing
        mujoco.mj_step(m, d)
        for i in range(d.ncon):
            c = d.contact[i]
            g = int(c.geom[1] if c.geom[0] in robot.floor_geoms else c.geom[0])
            if g in force:
                mujoco.mj_contactForce(m, d, i, f6)
                force[g] = max(force[g], abs(f6[0]))
    assert force[robot.feet[lost]] == 0.0
    assert sum(f > 0.1 for g, f in force.items() if g != robot.feet[lost]) >= 5


def test_weak_motor_scales_speed_gain_and_torque(nominal, robot):
    m = _model(sc.WeakMotor(side="right", factor=0.5))
    r, left = robot.motor_actuators["right"], robot.motor_actuators["left"]
    assert m.actuator_gainprm[r, 0] == pytest.approx(0.5 * nominal.actuator_gainprm[r, 0])
    np.testing.assert_allclose(m.actuator_forcerange[r], 0.5 * nominal.actuator_forcerange[r])
    assert m.actuator_biasprm[r, 2] == nominal.actuator_biasprm[r, 2]  # damping kept
    np.testing.assert_array_equal(m.actuator_gainprm[left], nominal.actuator_gainprm[left])
    # free-running crank speed at full command: half of the nominal's
    speeds = []
    for model in (nominal, m):
        d = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, d, 0)
        d.ctrl[r] = 3.5
        for _ in range(300):
            mujoco.mj_step(model, d)
        speeds.append(d.qvel[robot.motor_dofs["right"]])
    assert speeds[1] / speeds[0] == pytest.approx(0.5, abs=0.1)


def test_leg_tolerance_moves_loop_sites_by_at_most_the_tolerance(nominal, robot):
    m = _model(sc.LegTolerance(mm=0.5, seed=3))
    delta = m.site_pos[list(robot.loop_sites)] - nominal.site_pos[list(robot.loop_sites)]
    assert np.abs(delta).max() <= 0.5e-3 + 1e-12
    assert np.abs(delta).max() > 0.3e-3
    np.testing.assert_array_equal(delta[:, 1], 0.0)  # in the plane of the legs
    other = _model(sc.LegTolerance(mm=0.5, seed=4))
    assert not np.array_equal(other.site_pos, m.site_pos)


def test_terrain_variant_carves_a_heightfield_over_the_lowered_floor(robot):
    m = _model(sc.Rough(height_cm=2.0, seed=1))
    r = sc.RobotIndex.of(m)
    assert r.terrain_geom is not None and r.floor_geom is not None
    assert set(r.floor_geoms) == {r.terrain_geom, r.floor_geom}
    assert m.geom_type[r.floor_geom] == mujoco.mjtGeom.mjGEOM_PLANE
    below = sc.terrain.FLOOR_BELOW_TERRAIN_M
    assert m.geom_pos[r.floor_geom, 2] == pytest.approx(-0.02 - below)
    h = sc.terrain.hfield_heights(m)
    assert h.min() == pytest.approx(0.0) and h.max() == pytest.approx(1.0)
    assert m.geom_pos[r.terrain_geom, 2] == pytest.approx(-0.02)
    assert m.hfield_size[0, 2] == pytest.approx(0.02)
    # a height drawn below the one compiled: the floor goes down with the terrain's bottom
    drawn = sc.Rough(height_cm=1.0, build_height_cm=3.0)
    m = _model(drawn)
    r = sc.RobotIndex.of(m)
    assert m.geom_pos[r.terrain_geom, 2] == pytest.approx(-0.01)
    assert m.geom_pos[r.floor_geom, 2] == pytest.approx(-0.01 - below)
    env = ReplayEnv(scenario=sc.StepField(height_cm=1.0))
    env.reset(start_xy_cm=(20.0, 20.0), yaw=0.0)
    for _ in range(10):
        _, _, done, _ = env.step([1.0, 1.0, 0.0])
        assert not done
    assert env.base_pos_m[2] < env.home_qpos[2]  # it stands in the carved ground


def test_terrain_needs_a_floor_plane_at_the_origin():
    spec = mujoco.MjSpec.from_file(str(scene_path()))
    spec.delete(spec.geom("floor"))
    with pytest.raises(sc.ScenarioError, match="no geom named 'floor'"):
        sc.Rough(height_cm=2.0).terrain().add_to(spec)
    spec = mujoco.MjSpec.from_file(str(scene_path()))
    spec.geom("floor").pos = [0.0, 0.0, 0.1]
    with pytest.raises(sc.ScenarioError, match="a plane at the origin"):
        sc.Rough(height_cm=2.0).terrain().add_to(spec)


def test_off_the_terrain_patch_the_robot_stands_on_the_floor():
    """The heightfield covers +-1.5 m; past its edge the floor plane carries the robot. Before
    2026-12-22 the world ended there: a robot sliding off a slope fell 19-32 m in 5 s."""
    m = _model(sc.Rough(height_cm=2.0, seed=1))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    d.qpos[0] = 1.8  # 30 cm past the patch's edge
    mujoco.mj_forward(m, d)
    z0 = float(d.qpos[2])
    for _ in range(150):  # 1 s
        mujoco.mj_step(m, d)
    assert np.isfinite(d.qpos).all()
    floor_z = -0.02 - sc.terrain.FLOOR_BELOW_TERRAIN_M
    assert z0 + floor_z - 0.01 < d.qpos[2] < z0 + 0.005  # dropped onto the floor, no further


# ----------------------------------------------------------------- control and sensing
def _ctrl_trace(scenario, actions) -> np.ndarray:
    env = ReplayEnv(scenario=scenario)
    env.reset(start_xy_cm=(0.0, 0.0), yaw=0.0)
    out = []
    for a in actions:
        env.step(a)
        out.append(env.data.ctrl[env.policy_ctrl_ids].copy())
    return np.array(out)


ACTIONS = np.random.default_rng(0).uniform(-1, 1, size=(6, 3))


def test_latency_delays_by_exactly_one_control_step():
    plain = _ctrl_trace(None, ACTIONS)
    late = _ctrl_trace(sc.ActionLatency(steps=1), ACTIONS)
    np.testing.assert_allclose(late[1:], plain[:-1])
    neutral = task.action_to_controls(np.zeros(3), task.TaskConfig(), np)
    np.testing.assert_allclose(late[0], neutral)
    late2 = _ctrl_trace(sc.ActionLatency(steps=2), ACTIONS)
    np.testing.assert_allclose(late2[2:], plain[:-2])


def test_deadband_backlash_and_stuck_tail_act_on_the_commands():
    acts = np.array([[0.2, 0.2, 0.5], [0.8, 0.8, -0.5], [-0.8, -0.8, 0.0], [-0.8, -0.8, 1.0]])
    plain = _ctrl_trace(None, acts)
    dead = _ctrl_trace(sc.MotorDeadband(side="left", rad_s=1.0), acts)
    assert dead[0, 0] == 0.0 and dead[0, 1] == plain[0, 1]  # 0.7 rad/s < 1: ignored
    np.testing.assert_allclose(dead[1:], plain[1:])
    lash = _ctrl_trace(sc.Backlash(side="both", play_deg=10.0), acts)
    np.testing.assert_allclose(lash[:2], plain[:2])  # no reversal yet
    # reversal at 2.8 rad/s for 0.1 s = 0.28 rad of travel, 0.1745 rad of it play
    frac = 1.0 - math.radians(10.0) / (2.8 * 0.1)
    np.testing.assert_allclose(lash[2, :2], plain[2, :2] * frac)
    np.testing.assert_allclose(lash[3], plain[3])
    stuck = _ctrl_trace(sc.TailStuck(angle_rad=0.2), acts)
    np.testing.assert_allclose(stuck[:, 2], 0.2)
    np.testing.assert_allclose(stuck[:, :2], plain[:, :2])


def test_noise_and_yaw_drift_change_only_the_observation():
    clean = ReplayEnv()
    noisy = ReplayEnv(scenario=sc.ObservationNoise(sigma=0.02) + sc.YawDrift(deg_per_s=2.0))
    o0 = clean.reset(start_xy_cm=(30.0, 40.0), yaw=0.5)
    n0 = noisy.reset(start_xy_cm=(30.0, 40.0), yaw=0.5)
    errs = [n0 - o0]
    for _ in range(20):
        o, _, _, i0 = clean.step([0.5, 0.5, 0.0])
        n, _, _, i1 = noisy.step([0.5, 0.5, 0.0])
        assert i1["distance_cm"] == pytest.approx(i0["distance_cm"])  # true state unchanged
        errs.append(n - o)
    errs = np.array(errs)
    drift = math.radians(2.0) * 20 * 0.1
    # yaw (last entry): noise around the drift; positions: noise around 0
    assert np.mean(errs[-5:, 4]) == pytest.approx(drift, abs=0.03)
    assert 0.01 < np.std(errs[:, :2]) < 0.04
    again = ReplayEnv(scenario=noisy.scenario)
    np.testing.assert_array_equal(again.reset(start_xy_cm=(30.0, 40.0), yaw=0.5), n0)


# ------------------------------------------------------------------- composition
def test_composition_is_order_independent(nominal):
    parts = [
        sc.Friction(mu=0.5),
        sc.Payload(mass_kg=0.3),
        sc.WeakMotor(side="left", factor=0.7),
        sc.LostFoot(legs=("right_leg2",)),
        sc.LegTolerance(mm=0.2),
        sc.Slope(degrees=5.0, frame="world", azimuth_deg=30.0),
        sc.ActionLatency(),
        sc.MotorDeadband(),
    ]
    a = sc.compose(*parts)
    b = sc.compose(*reversed(parts))
    assert a == b
    ma, mb = nominal.__copy__(), nominal.__copy__()
    sc.apply_to_mj_model(ma, parts)
    sc.apply_to_mj_model(mb, list(reversed(parts)))
    for name in (
        "geom_friction",
        "body_mass",
        "body_ipos",
        "body_inertia",
        "actuator_gainprm",
        "actuator_forcerange",
        "geom_margin",
        "site_pos",
    ):
        np.testing.assert_allclose(getattr(ma, name), getattr(mb, name), err_msg=name)
    np.testing.assert_allclose(ma.opt.gravity, mb.opt.gravity)
    assert sc.compose() == sc.NOMINAL and sc.compose(sc.Friction()) == sc.Friction()


# ------------------------------------------------------- MJX model: batched vs C, field by field
def test_domain_randomization_matches_c_models_field_by_field(nominal, robot):
    jax = pytest.importorskip("jax")
    from mujoco import mjx

    spec = sc.DEFAULT_RANDOMIZATION + (
        sc.Uniform(sc.LostFoot(legs=("left_leg1",)), probability=0.5),
    )
    keys = jax.random.split(jax.random.PRNGKey(7), 6)
    batched, in_axes = sc.domain_randomize(mjx.put_model(nominal), keys, spec, robot)
    fields = [
        "geom_friction",
        "opt.gravity",
        "body_mass",
        "body_ipos",
        "body_inertia",
        "site_pos",
        "actuator_gainprm",
        "actuator_forcerange",
        "geom_margin",
        "opt.impratio",
        "body_subtreemass",
    ]
    for name in fields:
        axis = in_axes
        for part in name.split("."):
            axis = getattr(axis, part)
        assert axis == 0, name
    assert in_axes.geom_size is None and in_axes.dof_damping is None
    seen_lost = set()
    for k in range(len(keys)):
        u = np.asarray(sc.uniforms_for(spec, keys[k]), np.float64)
        parts = sc.scenarios_from_uniforms(spec, u)
        seen_lost.add(any(p.name == "lost_foot" for p in parts))
        m = nominal.__copy__()
        sc.apply_to_mj_model(m, parts)
        for name in fields:
            value = batched
            for part in name.split("."):
                value = getattr(value, part)
            ref = m
            for part in name.split("."):
                ref = getattr(ref, part)
            np.testing.assert_allclose(
                np.asarray(value[k]), ref, rtol=2e-5, atol=1e-6, err_msg=f"{name}, env {k}"
            )
    assert seen_lost == {True, False}  # the coin came up both ways in six envs


def test_randomization_fn_has_brax_signature(nominal, robot):
    jax = pytest.importorskip("jax")
    from mujoco import mjx

    fn = sc.randomization_fn((sc.Uniform(sc.Friction(), {"mu": (0.2, 1.5)}),), robot)
    model, axes = fn(mjx.put_model(nominal), rng=jax.random.split(jax.random.PRNGKey(0), 3))
    mu = np.asarray(model.geom_friction[:, robot.floor_geoms[0], 0])
    assert mu.shape == (3,) and np.all((mu >= 0.2) & (mu <= 1.5)) and len(set(mu)) == 3
    assert axes.geom_friction == 0 and axes.body_mass is None


def test_sample_draws_the_same_distribution_with_numpy():
    rng = np.random.default_rng(0)
    draws = [sc.sample(sc.DEFAULT_RANDOMIZATION, rng) for _ in range(200)]
    mus = [p.mu for parts in draws for p in parts if p.name == "friction"]
    assert len(mus) == 200 and 0.2 <= min(mus) and max(mus) <= 1.5
    weak = sum(any(p.name == "weak_motor" for p in parts) for parts in draws)
    assert 20 < weak < 100  # two items at 15 % each
    tol = [p for parts in draws for p in parts if p.name == "leg_tolerance"]
    assert all(isinstance(p.seed, int) and 0 <= p.seed <= 63 for p in tol)


def test_label_names_every_parameter():
    assert sc.Friction(mu=0.5).label() == "friction(mu=0.5)"
    s = sc.compose(sc.ActionLatency(), sc.Friction())
    assert s.label() == "latency(steps=1) + friction(mu=0.3)"
    assert dataclasses.replace(sc.Slope(), degrees=7.0).degrees == 7.0


@needs_warp
def test_friction_reaches_mujoco_warp_impratio(nominal, robot):
    """MuJoCo Warp reads 1/sqrt(impratio) from a copy made by mjx.put_model: the friction
    scenario must update that copy too, per env, or the compensation silently does nothing."""
    jax = pytest.importorskip("jax")
    from mujoco import mjx

    from scorpion_mjx.envs.physics_mjx import warp_ready_model

    model = mjx.put_model(warp_ready_model(nominal), impl="warp")
    spec = (sc.Uniform(sc.Friction(), {"mu": (0.2, 1.5)}),)
    keys = jax.random.split(jax.random.PRNGKey(1), 4)
    batched, axes = sc.domain_randomize(model, keys, spec, robot)
    mu = np.asarray(batched.geom_friction[:, robot.floor_geoms[0], 0])
    expect = 1.0 / np.sqrt(np.minimum(1.0, 0.5 * mu**2 * (1 + mu**2)))
    np.testing.assert_allclose(np.asarray(batched.opt._impl.impratio_invsqrt), expect, rtol=1e-5)
    assert axes.opt._impl.impratio_invsqrt == 0
