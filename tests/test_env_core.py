"""ScorpionNav on both backends: reset/step under jit and vmap, task math, invalid physics.

Runs on the real scene (``models/mjcf/scene.xml``) when it exists and on the stand-in
otherwise. Every check is batched over ``B`` envs in one ``jit(vmap(step))`` per backend,
compiled once per module (an MJX step takes tens of seconds to compile on a CPU), with one
scenario per lane.
"""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest
from brax.envs.wrappers import training as brax_training
from markers import needs_warp, warp_overflow_warnings

from scorpion_mjx import task
from scorpion_mjx.envs import EnvConfig, ScorpionNav, State, default_model_path, make_env

pytestmark = pytest.mark.timeout(900)

B = 4
BACKENDS = ("mujoco", "mjx")


@pytest.fixture(scope="module")
def model_path():
    return default_model_path()


@pytest.fixture(scope="module")
def sims(model_path):
    """Per backend: the env and its jit(vmap(reset)), jit(vmap(step)), built on first use."""
    cache: dict[str, SimpleNamespace] = {}

    def get(backend: str) -> SimpleNamespace:
        if backend not in cache:
            env = make_env(backend, model_path=model_path)
            cache[backend] = SimpleNamespace(
                env=env, reset=jax.jit(jax.vmap(env.reset)), step=jax.jit(jax.vmap(env.step))
            )
        return cache[backend]

    return get


def posed(sim, xy_cm, yaw, target_cm) -> State:
    """B states at given base poses and waypoints (home joints, zero velocity)."""
    env: ScorpionNav = sim.env
    state = sim.reset(jax.random.split(jax.random.PRNGKey(3), B))
    qpos = jax.vmap(env.start_qpos)(jnp.asarray(xy_cm, jnp.float32), jnp.asarray(yaw, jnp.float32))
    ps = env.physics.replace(state.pipeline_state, qpos=qpos, qvel=jnp.zeros((B, env.mj_model.nv)))
    state = state.replace(pipeline_state=ps)
    return jax.vmap(env.set_target)(state, jnp.asarray(target_cm, jnp.float32))


def paper_reward(qpos_base_xy_m: np.ndarray, target_cm: np.ndarray) -> np.ndarray:
    """The paper's eq. 4 written out: -2e-3 * distance in cm to the waypoint."""
    d = np.hypot(
        qpos_base_xy_m[:, 0] * 100 - target_cm[:, 0], qpos_base_xy_m[:, 1] * 100 - target_cm[:, 1]
    )
    return -2e-3 * d


@pytest.mark.parametrize("backend", BACKENDS)
def test_reset_jit_vmap(sims, backend):
    sim = sims(backend)
    env = sim.env
    s = sim.reset(jax.random.split(jax.random.PRNGKey(0), B))
    assert isinstance(s, State)
    assert s.obs.shape == (B, env.observation_size) == (B, 5)
    assert env.action_size == 3
    obs = np.asarray(s.obs)
    assert np.all(np.isfinite(obs))
    assert np.all(np.abs(obs[:, :2]) <= 1.0)
    assert np.all(np.abs(obs[:, 4]) <= math.pi + 1e-6)
    assert len({tuple(np.round(o, 5)) for o in obs}) == B  # different starts per key
    np.testing.assert_array_equal(np.asarray(s.info["target_cm"]), np.zeros((B, 2)))
    np.testing.assert_array_equal(np.asarray(s.info["steps"]), np.zeros(B))
    assert set(s.metrics) >= {"distance_cm", "reward", "speed_cm_s", "invalid", "nan_actions"}
    # Body level at the home keyframe's height and joints: only base x, y, yaw change.
    qpos = np.asarray(s.pipeline_state.qpos)
    a = env._qadr
    home = env.home_qpos
    np.testing.assert_allclose(qpos[:, a + 2], home[a + 2], atol=1e-6)
    rest = np.r_[0:a, a + 7 : env.mj_model.nq]
    np.testing.assert_allclose(
        qpos[:, rest], np.broadcast_to(home[rest], (B, rest.size)), atol=1e-6
    )
    rpy = task.quat_to_rpy(qpos[:, a + 3 : a + 7], np)
    home_rpy = task.quat_to_rpy(home[a + 3 : a + 7], np)
    np.testing.assert_allclose(rpy[:, :2], np.broadcast_to(home_rpy[:2], (B, 2)), atol=1e-5)
    np.testing.assert_allclose(obs[:, :2], qpos[:, a : a + 2], atol=1e-6)  # /100 cm = m
    assert s.data is s.pipeline_state


@pytest.mark.parametrize("backend", BACKENDS)
def test_reset_without_forward_steps_like_a_full_reset(sims, backend):
    """``reset(rng, forward=False)`` (the training auto-reset's path) gives the same obs,
    metrics and next step as a full reset: the observation needs only qpos, and a step starts
    with a forward pass."""
    sim = sims(backend)
    keys = jax.random.split(jax.random.PRNGKey(11), B)
    full = sim.reset(keys)
    lazy = jax.jit(jax.vmap(lambda k: sim.env.reset(k, forward=False)))(keys)
    np.testing.assert_array_equal(np.asarray(lazy.obs), np.asarray(full.obs))
    for name in ("distance_cm", "reward"):
        np.testing.assert_array_equal(
            np.asarray(lazy.metrics[name]), np.asarray(full.metrics[name])
        )
    action = jnp.asarray(np.tile([[0.7, -0.4, 0.2]], (B, 1)))
    a, b = sim.step(full, action), sim.step(lazy, action)
    np.testing.assert_allclose(np.asarray(b.obs), np.asarray(a.obs), atol=1e-6)
    np.testing.assert_allclose(
        np.asarray(b.pipeline_state.qpos), np.asarray(a.pipeline_state.qpos), atol=1e-6
    )


@pytest.mark.parametrize("backend", BACKENDS)
def test_reward_and_obs_on_known_poses(sims, backend):
    sim = sims(backend)
    xy = np.array([[30.0, -40.0], [-100.0, 100.0], [0.0, 0.0], [55.0, 12.0]])
    yaw = np.array([0.3, -2.5, 0.0, 3.0])
    target = np.array([[0.0, 0.0], [0.0, 0.0], [20.0, -10.0], [-50.0, -50.0]])
    s = posed(sim, xy, yaw, target)
    obs = np.asarray(s.obs)
    np.testing.assert_allclose(obs[:, :2], (xy - target) / 100.0, atol=1e-6)
    np.testing.assert_allclose(obs[:, 4], yaw, atol=1e-5)
    s1 = sim.step(s, jnp.zeros((B, 3)))
    base_xy = np.asarray(s1.pipeline_state.qpos)[:, sim.env._qadr : sim.env._qadr + 2]
    np.testing.assert_allclose(
        np.asarray(s1.reward), paper_reward(base_xy, target), rtol=1e-5, atol=1e-6
    )
    np.testing.assert_allclose(np.asarray(s1.metrics["reward"]), np.asarray(s1.reward), rtol=1e-6)
    np.testing.assert_allclose(
        np.asarray(s1.metrics["distance_cm"]), -paper_reward(base_xy, target) / 2e-3, rtol=1e-5
    )
    np.testing.assert_allclose(np.asarray(s1.obs)[:, :2], (base_xy * 100 - target) / 100, atol=1e-5)
    assert np.all(np.asarray(s1.done) == 0)
    np.testing.assert_array_equal(np.asarray(s1.info["steps"]), np.ones(B))
    # Speed: planar displacement over the control step.
    moved = np.linalg.norm(base_xy * 100 - xy, axis=1) / sim.env.dt
    np.testing.assert_allclose(np.asarray(s1.metrics["speed_cm_s"]), moved, rtol=1e-3, atol=1e-3)


@pytest.mark.parametrize("backend", BACKENDS)
def test_waypoint_shift(sims, backend):
    """Same pose, target moved: the obs shifts by the move / 100, the physics is unchanged."""
    sim = sims(backend)
    xy = np.array([[40.0, 10.0]] * 2 + [[-20.0, 70.0]] * 2)
    yaw = np.array([0.5, 0.5, -1.0, -1.0])
    target = np.array([[-50.0, -50.0], [0.0, 0.0], [0.0, 0.0], [35.0, -80.0]])
    s = posed(sim, xy, yaw, target)
    obs = np.asarray(s.obs)
    np.testing.assert_allclose(obs[0, :2] - obs[1, :2], (target[1] - target[0]) / 100, atol=1e-6)
    np.testing.assert_allclose(obs[0, 2:], obs[1, 2:], atol=1e-7)
    action = jnp.asarray(np.tile([[0.2, 0.1, 0.3]], (B, 1)))
    s1 = sim.step(s, action)
    q = np.asarray(s1.pipeline_state.qpos)
    np.testing.assert_allclose(q[0], q[1], atol=1e-6)
    np.testing.assert_allclose(q[2], q[3], atol=1e-6)
    a = sim.env._qadr
    np.testing.assert_allclose(
        np.asarray(s1.reward), paper_reward(q[:, a : a + 2], target), rtol=1e-5
    )
    o1 = np.asarray(s1.obs)
    np.testing.assert_allclose(o1[3, :2] - o1[2, :2], (target[2] - target[3]) / 100, atol=1e-5)
    # Moving the target of a running episode (the paper's waypoint-shift run).
    moved = jax.vmap(sim.env.set_target)(s1, jnp.asarray(target[::-1].copy(), jnp.float32))
    np.testing.assert_allclose(
        np.asarray(moved.obs)[:, :2], (q[:, a : a + 2] * 100 - target[::-1]) / 100, atol=1e-5
    )


@pytest.mark.parametrize("backend", BACKENDS)
def test_invalid_physics_terminates_with_penalty_and_finite_state(sims, backend):
    sim = sims(backend)
    env = sim.env
    s = posed(sim, np.zeros((B, 2)), np.zeros(B), np.zeros((B, 2)))
    qpos = np.array(s.pipeline_state.qpos)
    qvel = np.array(s.pipeline_state.qvel)
    a, v = env._qadr, env._vadr
    qvel[1, v + 6 if env.mj_model.nv > v + 6 else v] = np.nan  # lane 1: NaN velocity
    qpos[2, a + 3 : a + 7] = [0.0, 1.0, 0.0, 0.0]  # lane 2: upside down
    qpos[3, a] = np.nan  # lane 3: NaN position
    ps = env.physics.replace(s.pipeline_state, qpos=jnp.asarray(qpos), qvel=jnp.asarray(qvel))
    steps = np.array([0.0, 7.0, 120.0, 499.0], np.float32)
    s = s.replace(pipeline_state=ps, info=dict(s.info, steps=jnp.asarray(steps)))
    s1 = sim.step(s, jnp.zeros((B, 3)))
    done = np.asarray(s1.done)
    np.testing.assert_array_equal(done, [0, 1, 1, 1])
    np.testing.assert_array_equal(np.asarray(s1.metrics["invalid"]), [0, 1, 1, 1])
    cfg = env.task
    expected = [float(task.termination_penalty(k, cfg, np)) for k in steps[1:]]
    np.testing.assert_allclose(np.asarray(s1.reward)[1:], expected, rtol=1e-6)
    assert expected[0] == pytest.approx((500 - 7) * -2e-3 * 600)
    # NaN never leaves the env: obs, reward, metrics and the physics state are finite and the
    # invalid envs were put back at a fresh start (home height, at rest).
    for leaf in jax.tree_util.tree_leaves((s1.obs, s1.reward, s1.metrics, s1.pipeline_state)):
        if jnp.issubdtype(leaf.dtype, jnp.floating):
            assert np.all(np.isfinite(np.asarray(leaf))), leaf
    q1 = np.asarray(s1.pipeline_state.qpos)
    np.testing.assert_allclose(q1[1:, a + 2], env.home_qpos[a + 2], atol=1e-6)
    np.testing.assert_array_equal(np.asarray(s1.pipeline_state.qvel)[1:], 0.0)
    assert np.all(np.abs(np.asarray(s1.obs)[1:, :2]) <= 1.0)
    # ... and step on normally from there.
    s1 = s1.replace(done=jnp.zeros(B), info=dict(s1.info, steps=jnp.zeros(B)))
    s2 = sim.step(s1, jnp.zeros((B, 3)))
    np.testing.assert_array_equal(np.asarray(s2.done), 0)


@pytest.mark.parametrize("backend", BACKENDS)
def test_nan_and_out_of_range_actions(sims, backend):
    sim = sims(backend)
    s = posed(sim, np.tile([[10.0, -30.0]], (B, 1)), np.full(B, 0.7), np.zeros((B, 2)))
    actions = jnp.asarray(
        [[np.nan, 0.5, 0.2], [0.0, 0.5, 0.2], [3.0, -2.0, np.inf], [1.0, -1.0, 0.0]], jnp.float32
    )
    s1 = sim.step(s, actions)
    np.testing.assert_array_equal(np.asarray(s1.metrics["nan_actions"]), [1, 0, 1, 0])
    np.testing.assert_array_equal(np.asarray(s1.done), 0)
    q = np.asarray(s1.pipeline_state.qpos)
    np.testing.assert_allclose(q[0], q[1], atol=1e-6)  # NaN counts as 0
    np.testing.assert_allclose(q[2], q[3], atol=1e-6)  # clipped to [-1, 1], inf -> 0
    ctrl = np.asarray(s1.pipeline_state.ctrl)
    ids = sim.env._policy_ids
    cfg = sim.env.task
    np.testing.assert_allclose(ctrl[0, ids], [0.0, 0.5 * 3.5, 0.2 * 0.365 - 0.105], rtol=1e-6)
    np.testing.assert_allclose(ctrl[2, ids], [3.5, -3.5, -0.105], rtol=1e-6)
    if sim.env._held_ids.size:
        np.testing.assert_allclose(ctrl[:, sim.env._held_ids], cfg.claw_hold_angle)


def test_unbatched_jit_and_controls_by_name(sims):
    """Single env under plain jit (mujoco backend: the callback then sees unbatched arrays)."""
    env = sims("mujoco").env
    s = jax.jit(env.reset)(jax.random.PRNGKey(1))
    assert s.obs.shape == (5,)
    s1 = jax.jit(env.step)(s, jnp.array([0.3, -0.2, 0.5]))
    assert s1.obs.shape == (5,) and s1.reward.shape == () and s1.done.shape == ()
    assert float(s1.info["steps"]) == 1.0
    m = env.mj_model
    for k, name in enumerate(task.POLICY_ACTUATORS):
        i = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        want = task.action_to_controls(np.array([0.3, -0.2, 0.5]), env.task, np)[k]
        assert float(s1.pipeline_state.ctrl[i]) == pytest.approx(want, rel=1e-6)


def test_episode_steps_standalone_and_under_brax_wrappers(model_path):
    """The env counts steps alone; under Brax's EpisodeWrapper it leaves counting to it."""
    env = make_env("mujoco", task=task.TaskConfig(episode_steps=3), model_path=model_path)
    step = jax.jit(env.step)
    s = env.reset(jax.random.PRNGKey(0))
    dones = []
    for _ in range(3):
        s = step(s, jnp.zeros(3))
        dones.append(float(s.done))
    assert dones == [0.0, 0.0, 1.0]
    assert float(s.info["truncation"]) == 1.0 and float(s.info["steps"]) == 3.0

    wrapped = brax_training.wrap(env, episode_length=5, action_repeat=1)
    wstep = jax.jit(wrapped.step)
    ws = jax.jit(wrapped.reset)(jax.random.split(jax.random.PRNGKey(0), 2))
    seen = []
    for _ in range(6):
        ws = wstep(ws, jnp.zeros((2, 3)))
        seen.append((float(ws.info["steps"][0]), float(ws.done[0])))
    # one count per step, truncation by the wrapper at 5 (not by the env's 3), then auto-reset
    assert seen == [(1, 0), (2, 0), (3, 0), (4, 0), (5, 1), (1, 0)]


def test_random_target(model_path):
    cfg = EnvConfig(random_target=True, target_half_cm=60.0)
    env = make_env("mujoco", config=cfg, model_path=model_path)
    s = jax.jit(jax.vmap(env.reset))(jax.random.split(jax.random.PRNGKey(5), 16))
    t = np.asarray(s.info["target_cm"])
    assert np.all(np.abs(t) <= 60.0) and np.std(t) > 5.0
    a = env._qadr
    base = np.asarray(s.pipeline_state.qpos)[:, a : a + 2] * 100
    np.testing.assert_allclose(np.asarray(s.obs)[:, :2], (base - t) / 100, atol=1e-5)


def test_near_starts_put_their_share_within_the_radius_any_heading(model_path):
    """``near_start_share``: that share of resets begins within ``near_start_cm`` of the
    (random) waypoint, headings still spread; every other start is the task's draw from the
    same key, and the waypoints are drawn as before."""
    keys = jax.random.split(jax.random.PRNGKey(11), 64)
    cfg = EnvConfig(random_target=True, target_half_cm=50.0)
    base = make_env("mujoco", config=cfg, model_path=model_path)
    near = make_env(
        "mujoco",
        config=dataclasses.replace(cfg, near_start_share=0.5, near_start_cm=4.0),
        model_path=model_path,
    )
    a = base._qadr

    def starts(reset):
        s = reset(keys)
        qpos = np.asarray(s.pipeline_state.qpos)
        rpy = task.quat_to_rpy(qpos[:, a + 3 : a + 7], np)
        return qpos[:, a : a + 2] * 100, np.asarray(s.info["target_cm"]), rpy

    base_reset = jax.jit(jax.vmap(base.reset))
    xy0, t0, _ = starts(base_reset)
    xy1, t1, rpy1 = starts(jax.jit(jax.vmap(near.reset)))
    np.testing.assert_array_equal(t0, t1)  # the waypoints are drawn as before
    d0, d1 = np.linalg.norm(xy0 - t0, axis=1), np.linalg.norm(xy1 - t1, axis=1)
    moved = d1 <= 4.0 + 1e-4
    assert 16 <= moved.sum() <= 48  # about half of 64
    assert np.ptp(rpy1[moved, 2]) > 4.0  # headings over most of the circle
    # the others are the task's starts from the same keys, unmoved
    np.testing.assert_allclose(xy1[~moved], xy0[~moved], rtol=1e-5, atol=1e-4)
    np.testing.assert_allclose(d1[~moved], d0[~moved], rtol=1e-5)
    assert np.mean(d0 <= 4.0) < 0.05  # the task's starts are seldom that close
    np.testing.assert_allclose(xy0, starts(base_reset)[0])  # the draw is deterministic
    with pytest.raises(ValueError, match="near_start_share"):
        EnvConfig(near_start_share=1.5)
    with pytest.raises(ValueError, match="near_start_cm"):
        EnvConfig(near_start_cm=0.0)


def test_config_validation(model_path):
    with pytest.raises(ValueError):
        make_env("bullet", model_path=model_path)
    with pytest.raises(ValueError):
        EnvConfig(mjx_impl="c")
    assert EnvConfig.from_dict(EnvConfig(target_cm=(1.0, 2.0)).to_dict()) == EnvConfig(
        target_cm=(1.0, 2.0)
    )
    for bad in (
        {"integrator": "implicit"},  # C MuJoCo has it, MJX does not
        {"jacobian": "banded"},
        {"ls_iterations": 0},
        {"solver_iterations": -1},
        {"warp_naconmax": 0},
        {"warp_worlds": 0},
        {"substep_unroll": 0},
    ):
        with pytest.raises(ValueError, match=next(iter(bad))):
            EnvConfig(**bad)


def test_simulation_overrides_reach_both_backends(model_path):
    """integrator / jacobian / iteration overrides change the model each backend simulates."""
    cfg = EnvConfig(integrator="euler", jacobian="sparse", solver_iterations=3, ls_iterations=5)
    for backend in BACKENDS:
        env = make_env(backend, config=cfg, model_path=model_path)
        opt = env.mj_model.opt
        assert opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
        assert opt.jacobian == mujoco.mjtJacobian.mjJAC_SPARSE
        assert (opt.iterations, opt.ls_iterations) == (3, 5)
        if backend == "mjx":
            assert int(env.mjx_model.opt.integrator) == int(mujoco.mjtIntegrator.mjINT_EULER)
    default = make_env("mujoco", model_path=model_path).mj_model.opt
    assert default.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


# ----------------------------------------------------------------------------- physics agreement
#: Control steps compared. Lanes: walk forward, turn in place, walk backward, curve, with the
#: tail moving. Random actions are left out: on both models they reach chaotic contact
#: sequences where float32 rounding alone changes the outcome by millimetres.
K = 20


def _actions(model_path) -> np.ndarray:
    # The stand-in (a wheeled toy) rears up under large crank torques, so it gets slow ones.
    amp = 0.12 if model_path.name == "standin_scene.xml" else 0.8
    k = np.arange(K, dtype=np.float64)
    one = np.ones(K)
    lanes = [
        (amp * one, amp * one, 0.5 * np.sin(0.5 * k)),
        (amp * one, -amp * one, 0.0 * one),
        (-amp * one, -amp * one, -0.5 * one),
        (amp * one, 0.4 * amp * one, 0.3 * np.cos(0.4 * k)),
    ]
    return np.stack([np.stack(lane, -1) for lane in lanes], 1).astype(np.float32)  # (K, B, 3)


_START_XY = np.array([[10.0, 20.0], [-50.0, 30.0], [0.0, 0.0], [70.0, -70.0]])
_START_YAW = np.array([0.3, -2.0, 1.0, 3.0])


@pytest.fixture(scope="module")
def c_reference(sims, model_path):
    """Plain C MuJoCo (float64 ``mj_step`` loop, warmstart kept) from the same starts."""
    env = sims("mujoco").env
    m = env.mj_model
    acts = _actions(model_path)
    qpos0 = np.asarray(jax.vmap(env.start_qpos)(_START_XY, _START_YAW), np.float64)
    traj_q, traj_v = [], []
    for b in range(B):
        d = mujoco.MjData(m)
        d.qpos[:] = qpos0[b]
        mujoco.mj_forward(m, d)
        qs, vs = [d.qpos.copy()], [d.qvel.copy()]
        for k in range(K):
            d.ctrl[:] = np.asarray(env.controls(jnp.asarray(acts[k, b])), np.float64)
            mujoco.mj_step(m, d, nstep=env.substeps)
            qs.append(d.qpos.copy())
            vs.append(d.qvel.copy())
        traj_q.append(qs)
        traj_v.append(vs)
    # (K + 1, B, nq), (K + 1, B, nv)
    return np.swapaxes(np.array(traj_q), 0, 1), np.swapaxes(np.array(traj_v), 0, 1)


def _yaw(q: np.ndarray, a: int) -> np.ndarray:
    return task.quat_to_rpy(q[..., a + 3 : a + 7], np)[..., 2]


def _angle_diff(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return np.abs((x - y + np.pi) % (2 * np.pi) - np.pi)


@pytest.mark.parametrize(
    ("backend", "pos_tol_m", "yaw_tol"),
    [
        # Same engine: differs only by the float32 state kept between control steps and the
        # cold solver warmstart mujoco.rollout starts each control step with.
        ("mujoco", 1e-3, 1e-3),
        # MJX-JAX (float32, its own collision code, no J_dot*v term for the loops' connect
        # constraints) drifts from C MuJoCo by ~0.3-1.5 mm per control step on the scorpion,
        # ~1 cm after 20 steps of a walk that covers ~12 cm.
        ("mjx", 2.5e-2, 0.05),
    ],
)
def test_backend_trajectory_matches_c_mujoco(
    sims, c_reference, model_path, backend, pos_tol_m, yaw_tol
):
    """20 control steps with the same actions: base position and heading track C MuJoCo."""
    sim = sims(backend)
    a = sim.env._qadr
    s = posed(sim, _START_XY, _START_YAW, np.zeros((B, 2)))
    qs = [np.asarray(s.pipeline_state.qpos)]
    for act in _actions(model_path):
        s = sim.step(s, jnp.asarray(act))
        assert not np.any(np.asarray(s.done))
        qs.append(np.asarray(s.pipeline_state.qpos))
    q = np.array(qs)
    ref_q, _ = c_reference
    pos_err = np.abs(q[..., a : a + 3] - ref_q[..., a : a + 3]).max(axis=(0, 2))
    yaw_err = _angle_diff(_yaw(q, a), _yaw(ref_q, a)).max(axis=0)
    travel = np.linalg.norm(ref_q[-1, :, a : a + 2] - ref_q[0, :, a : a + 2], axis=-1)
    turned = _angle_diff(_yaw(ref_q[-1], a), _yaw(ref_q[0], a))
    print(
        f"\n{backend} vs C MuJoCo over {K} control steps, per lane: base position error (mm) "
        f"{np.round(pos_err * 1e3, 3)}, yaw error (rad) {np.round(yaw_err, 4)}; "
        f"C travelled (cm) {np.round(travel * 100, 2)}, turned (rad) {np.round(turned, 3)}"
    )
    assert np.all(pos_err < pos_tol_m)
    assert np.all(yaw_err < yaw_tol)
    # the comparison is not vacuous: the robot moved (>= 1 cm) and turned (>= 0.1 rad)
    assert travel.max() > 0.01 and turned.max() > 0.1


def test_backends_give_the_same_transitions(sims, c_reference, model_path):
    """One control step from the same (C reference) states on both backends agrees.

    Tolerances: base position within 5 mm, hence reward within 1e-3 (5 mm = 0.5 cm at 2e-3
    per cm), observation within 0.02, same ``done``. Measured on the scorpion: 3.9 mm for the
    spin-up from rest (step 0, both motors from 0 to 2.8 rad/s within the step), <= 1.6 mm
    later, at the 1/150 s timestep (at 1/200 s it was <= 1.2 mm): MJX lacks the J̇·v term of
    the loop constraints, which matters most in that transient.
    """
    ref_q, ref_v = c_reference
    acts = _actions(model_path)
    mj, mx = sims("mujoco"), sims("mjx")
    a = mj.env._qadr
    errs = []
    base_c = posed(mj, _START_XY, _START_YAW, np.zeros((B, 2)))
    base_x = posed(mx, _START_XY, _START_YAW, np.zeros((B, 2)))
    for k in (0, 5, 10, 19):
        q = jnp.asarray(ref_q[k], jnp.float32)
        v = jnp.asarray(ref_v[k], jnp.float32)
        sc = base_c.replace(pipeline_state=mj.env.physics.replace(base_c.pipeline_state, q, v))
        sx = base_x.replace(pipeline_state=mx.env.physics.replace(base_x.pipeline_state, q, v))
        nc = mj.step(sc, jnp.asarray(acts[k]))
        nx = mx.step(sx, jnp.asarray(acts[k]))
        qc, qx = np.asarray(nc.pipeline_state.qpos), np.asarray(nx.pipeline_state.qpos)
        errs.append(np.abs(qc - qx)[:, a : a + 3].max())
        np.testing.assert_allclose(np.asarray(nc.reward), np.asarray(nx.reward), atol=1e-3)
        np.testing.assert_allclose(np.asarray(nc.obs), np.asarray(nx.obs), atol=2e-2)
        np.testing.assert_array_equal(np.asarray(nc.done), np.asarray(nx.done))
    print(
        "\none-step base position differences mujoco vs mjx (mm):",
        np.round(np.array(errs) * 1e3, 3),
    )
    assert max(errs) < 5e-3


@needs_warp
def test_warp_impl_steps_like_jax_impl(model_path, capfd):
    """EnvConfig(mjx_impl="warp") runs the same env (on CPU here, slowly) close to the JAX impl.

    The two solvers are different code (Warp adds the J-dot term of connect constraints that
    MJX-JAX lacks), so a few control steps of walking agree to a centimetre, not to float32.
    """
    n = 2
    obs = {}
    for impl in ("jax", "warp"):
        env = make_env("mjx", config=EnvConfig(mjx_impl=impl, warp_worlds=n), model_path=model_path)
        s = jax.jit(jax.vmap(env.reset))(jax.random.split(jax.random.PRNGKey(0), n))
        step = jax.jit(jax.vmap(env.step))
        for _ in range(3):
            s = step(s, jnp.tile(jnp.array([[1.0, 0.5, 0.0]]), (n, 1)))
        assert not np.any(np.asarray(s.metrics["invalid"]))
        obs[impl] = np.asarray(s.obs)
        if impl == "warp":  # one world's most contacts (11 spheres + a box's 8 corners), x batch
            assert env.physics.warp_sizes["naconmax"] == 19 * n
    np.testing.assert_allclose(obs["warp"], obs["jax"], atol=0.02)
    # the buffers held every contact: Warp prints a warning when it has to skip some
    assert not warp_overflow_warnings(capfd.readouterr().out)


def test_warp_capacities_bound_each_colliding_pair():
    """MuJoCo Warp's buffer sizes come from the pairs that can collide and the most contacts
    Warp writes per pair: no warp needed to compute them."""
    import mujoco

    from scorpion_mjx.envs.physics_mjx import warp_capacities

    xml = """<mujoco><worldbody>
      <geom name="floor" type="plane" size="1 1 .1" contype="1" conaffinity="0"/>
      <body pos="0 0 1"><freejoint/>
        <geom type="box" size=".1 .1 .1" contype="0" conaffinity="1"/>
        <geom type="sphere" size=".05" pos=".2 0 0" contype="0" conaffinity="1"/>
      </body>
      <body pos="1 0 1"><freejoint/>
        <geom type="capsule" size=".05 .1" contype="0" conaffinity="1"/>
        <geom type="sphere" size=".05" contype="0" conaffinity="0"/>
      </body>
    </worldbody></mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    # floor-box 8, floor-sphere 1, floor-capsule 2; robot geoms never collide with each other
    # (contype 0) and the last sphere with nothing; rows: 4 per pyramidal condim-3 contact
    assert warp_capacities(m) == (11, 44)
    m.opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    assert warp_capacities(m) == (11, 33)


def test_warp_sizes_on_a_heightfield_count_four_contacts_and_one_ccd_row_per_pair():
    """MuJoCo Warp's heightfield kernel writes at most 4 contacts for a geom, and with a
    heightfield it sizes its CCD scratch (~5 kB a row) by naccdmax: counting 50 contacts per
    heightfield pair and leaving naccdmax at naconmax asked an H100 for 3.3 GB of scratch at
    1,024 envs on rough ground (2026-12-22)."""
    import mujoco

    from scorpion_mjx.envs.physics_mjx import warp_buffer_sizes, warp_capacities, warp_ccd_rows

    xml = """<mujoco><asset><hfield name="h" nrow="5" ncol="5" size="1 1 .02 .05"/></asset>
      <worldbody>
      <geom name="floor" type="plane" size="1 1 .1" pos="0 0 -.1" contype="1" conaffinity="0"/>
      <geom name="ground" type="hfield" hfield="h" contype="1" conaffinity="0"/>
      <body pos="0 0 1"><freejoint/>
        <geom type="box" size=".1 .1 .1" contype="0" conaffinity="1"/>
        <geom type="sphere" size=".05" pos=".2 0 0" contype="0" conaffinity="1"/>
      </body>
    </worldbody></mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    # floor-box 8 + floor-sphere 1; heightfield-box 4 + heightfield-sphere 4
    assert warp_capacities(m)[0] == 17
    assert warp_ccd_rows(m) == 2  # the two heightfield pairs; plane pairs are primitive
    sizes = warp_buffer_sizes(m, worlds=1024)
    assert sizes == {"naconmax": 17 * 1024, "njmax": warp_capacities(m)[1], "naccdmax": 2048}
    assert warp_buffer_sizes(m, 8, naconmax=5, njmax=7) == {
        "naconmax": 5,
        "njmax": 7,
        "naccdmax": 16,
    }


def test_warp_sizes_of_the_committed_scene_and_its_rough_variant(model_path):
    """The flat scene has no heightfield (no naccdmax: Warp bounds that scratch itself); the
    rough-ground variant adds the robot's twelve colliding geoms on the heightfield."""
    import mujoco

    from scorpion_mjx import scenarios as sc
    from scorpion_mjx.envs.physics_mjx import warp_buffer_sizes, warp_capacities, warp_ccd_rows

    flat = mujoco.MjModel.from_xml_path(str(model_path))
    assert warp_ccd_rows(flat) is None and "naccdmax" not in warp_buffer_sizes(flat, 4)
    assert warp_capacities(flat)[0] == 19
    rough = sc.load_mj_model(model_path, sc.Rough(height_cm=2.0, seed=1))
    assert warp_capacities(rough)[0] == 19 + 12 * 4  # was 19 + 12 * 50 = 619
    assert warp_ccd_rows(rough) == 12
    assert warp_buffer_sizes(rough, 1024)["naccdmax"] == 12 * 1024


def test_unrolled_substep_scan_simulates_the_same_steps(model_path):
    """``substep_unroll`` only changes how the substep loop is compiled, not what it computes:
    one control step with the scan unrolled by 3 (5 iterations of 3 substeps) lands where the
    plain loop does (MJX, float32; XLA may fuse the unrolled body differently)."""
    loop = make_env("mjx", config=EnvConfig(), model_path=model_path).physics
    unrolled = make_env("mjx", config=EnvConfig(substep_unroll=3), model_path=model_path).physics
    assert (loop.unroll, unrolled.unroll) == (1, 3)
    d0 = loop.init(loop._data0.qpos, loop._data0.qvel, loop._data0.ctrl)
    ctrl = np.full(loop.mj_model.nu, 0.3, np.float32)
    a = jax.jit(loop.step)(d0, ctrl)
    b = jax.jit(unrolled.step)(d0, ctrl)
    assert np.all(np.isfinite(np.asarray(a.qpos)))
    np.testing.assert_allclose(np.asarray(b.qpos), np.asarray(a.qpos), atol=1e-5)
    np.testing.assert_allclose(np.asarray(b.qvel), np.asarray(a.qvel), atol=1e-3)


@needs_warp
def test_warp_overflow_is_seen_in_the_printed_output(model_path, capfd):
    """The overflow checks above can fail: a contact buffer too small for the batch makes
    MuJoCo Warp print an overflow warning, and ``warp_overflow_warnings`` finds it."""
    n = 2
    cfg = EnvConfig(mjx_impl="warp", warp_worlds=n, warp_naconmax=2)
    env = make_env("mjx", config=cfg, model_path=model_path)
    s = jax.jit(jax.vmap(env.reset))(jax.random.split(jax.random.PRNGKey(1), n))
    s = jax.jit(jax.vmap(env.step))(s, jnp.zeros((n, env.action_size)))
    jax.block_until_ready(s.obs)
    assert any("naconmax" in line for line in warp_overflow_warnings(capfd.readouterr().out))


@needs_warp
def test_fused_warp_substeps_match_one_call_per_substep(model_path, capfd):
    """EnvConfig(substep_fusion=5) runs 5 MuJoCo Warp steps per MJX call (3 calls per control
    step instead of 15), the default all 15 in one call, and both simulate the same thing as one
    call per substep: batched env steps under different actions agree to float32 rounding.

    On a GPU MuJoCo Warp is not bit-reproducible (its kernels accumulate with atomics): two runs
    of one call per substep parted by 2.1e-6 in qpos after 3 control steps on an H200, where
    fusion parted from them by 1.3e-6 to 2.3e-6. So the tolerance is the plain loop's own
    run-to-run spread (0 on the CPU, where the check is 1e-6) times 4, plus 1e-6; a wrong
    number of steps or a lost control moves qpos by orders of magnitude more.
    """
    n = 2
    actions = jnp.array([[1.0, 0.5, 0.0], [-0.5, 1.0, 0.3]])
    # The plain loop twice (separate envs, as measured on the H200): its own run-to-run spread.
    runs = {"plain": (1, 1), "plain again": (1, 1), "fused 5": (5, 5), "default": (None, 15)}
    states = {}
    for name, (fusion, used) in runs.items():
        cfg = EnvConfig(mjx_impl="warp", warp_worlds=n, substep_fusion=fusion)
        env = make_env("mjx", config=cfg, model_path=model_path)
        assert env.physics.fusion == used
        s = jax.jit(jax.vmap(env.reset))(jax.random.split(jax.random.PRNGKey(1), n))
        step = jax.jit(jax.vmap(env.step))
        for _ in range(3):
            s = step(s, actions)
        assert not np.any(np.asarray(s.metrics["invalid"]))
        states[name] = s
    a = states["plain"]
    assert float(np.ptp(np.asarray(a.obs)[:, 0])) > 1e-4  # the two envs did differ

    def qpos(st: State) -> np.ndarray:
        return np.asarray(st.pipeline_state.qpos)

    def obs(st: State) -> np.ndarray:
        return np.asarray(st.obs)

    again = states["plain again"]
    tol_qpos = 1e-6 + 4 * float(np.max(np.abs(qpos(again) - qpos(a))))
    tol_obs = 1e-5 + 4 * float(np.max(np.abs(obs(again) - obs(a))))
    for name in ("fused 5", "default"):
        b = states[name]
        np.testing.assert_allclose(obs(b), obs(a), rtol=0, atol=tol_obs, err_msg=name)
        np.testing.assert_allclose(qpos(b), qpos(a), rtol=0, atol=tol_qpos, err_msg=name)
        np.testing.assert_allclose(
            np.asarray(b.pipeline_state.time), np.asarray(a.pipeline_state.time)
        )
    assert not warp_overflow_warnings(capfd.readouterr().out)


def test_default_substep_fusion_is_one_call_per_substep_on_jax(model_path):
    env = make_env("mjx", model_path=model_path)
    assert env.config.substep_fusion is None
    assert env.physics.fusion == 1


@needs_warp
def test_default_substep_fusion_falls_back_where_the_binding_cannot_be_fused(
    model_path, monkeypatch
):
    """A mujoco-mjx whose Warp binding ``fused_step`` cannot re-bind: the default warns and runs
    one call per substep; a fusion the user named still fails with the binding's error."""
    from scorpion_mjx.envs import warp_substeps
    from scorpion_mjx.envs.physics_mjx import MjxPhysics

    def unfusable(n: int):
        raise RuntimeError("this mujoco-mjx's Warp binding is not laid out as expected")

    monkeypatch.setattr(warp_substeps, "fused_step", unfusable)
    m = make_env("mujoco", model_path=model_path).mj_model
    with pytest.warns(UserWarning, match="falling back to one MJX call per physics substep"):
        phys = MjxPhysics(m, 15, impl="warp", unroll=15)
    assert (phys.fusion, phys.unroll) == (1, 15)
    with pytest.raises(RuntimeError, match="not laid out"):
        MjxPhysics(m, 15, impl="warp", fusion=15)


def test_substep_fusion_needs_warp_and_a_divisor(model_path):
    with pytest.raises(ValueError, match="mjx_impl='warp'"):
        EnvConfig(substep_fusion=3)
    with pytest.raises(ValueError, match="substep_fusion"):
        EnvConfig(mjx_impl="warp", substep_fusion=0)
    from scorpion_mjx.envs.physics_mjx import MjxPhysics

    m = make_env("mujoco", model_path=model_path).mj_model
    with pytest.raises(ValueError, match="divide the 15 physics substeps"):
        MjxPhysics(m, 15, impl="warp", fusion=4)
    with pytest.raises(ValueError, match="needs impl='warp'"):
        MjxPhysics(m, 15, impl="jax", fusion=3)


def test_fused_step_rejects_a_bad_count():
    from scorpion_mjx.envs.warp_substeps import fused_step

    for bad in (0, -2, 1.5):
        with pytest.raises(ValueError, match="positive int"):
            fused_step(bad)
