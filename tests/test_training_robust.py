"""Randomized training: the ``robust`` preset, per-episode draws in the JAX env, their errors,
and a tiny randomized PPO run on the CPU (MJX backend) that writes what it was trained on.

The draws are checked against the C MuJoCo side: one env's uniforms turned into concrete
scenarios (``scenarios_from_uniforms``) and applied to a C model give the same fields the JAX
env steps with. Only the two tests that compile an MJX step are slow.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from markers import needs_scene, needs_warp
from tiny_runs import tiny_run_config

from scorpion_mjx import scenarios as sc
from scorpion_mjx.paths import scene_path
from scorpion_mjx.training.cli import main
from scorpion_mjx.training.presets import (
    IMITATE,
    PRESETS,
    ROBUST_BUDGET_ENV_STEPS,
    ROBUST_CONTROLLER_LOSS,
    ROBUST_REWARD_INSIDE_BONUS,
    TrainConfig,
    get_preset,
)
from scorpion_mjx.training.runner import steps_layout


# ----------------------------------------------------------------------- config and preset
def test_robust_preset_is_fast_from_the_imitation_with_the_scenarios_drawn():
    fast, robust = get_preset("fast"), get_preset("robust")
    for name in ("backend", "num_envs", "unroll_length", "batch_size", "num_minibatches"):
        assert getattr(robust, name) == getattr(fast, name), name
    # the paper's reward and a bonus for holding the waypoint
    assert robust.task == {**fast.task, "reward_inside_bonus": ROBUST_REWARD_INSIDE_BONUS}
    # held to the heading controller near the waypoint (training/controller_loss.py)
    assert robust.controller_loss == ROBUST_CONTROLLER_LOSS > 0
    assert robust.controller_loss_radius_cm == 5.0
    assert robust.randomization == "robust_faults" and robust.init_policy == IMITATE
    assert sc.get_randomization("robust_faults").edits_model
    assert robust.num_timesteps == ROBUST_BUDGET_ENV_STEPS
    assert steps_layout(robust)["total_env_steps"] == ROBUST_BUDGET_ENV_STEPS
    assert steps_layout(robust)["env_steps_per_eval"] == steps_layout(fast)["env_steps_per_eval"]
    # the nominal criterion is watched but does not end a robust run
    assert robust.criterion_check and not robust.stop_at_criterion
    for n in (1, 2, 4, 8):
        robust.validate(device_count=n)
    assert all(PRESETS[p].randomization is None for p in ("paper", "fast", "cpu", "smoke"))


def test_robust_cpu_preset_is_robust_on_c_mujoco_with_its_critic():
    robust, rcpu = get_preset("robust"), get_preset("robust_cpu")
    same = ("task", "env_config", "num_envs", "unroll_length", "batch_size", "num_minibatches")
    same = (*same, "controller_loss", "controller_loss_radius_cm")
    for name in (*same, "num_updates_per_batch", "learning_rate", "randomization", "init_policy"):
        assert getattr(rcpu, name) == getattr(robust, name), name
    assert rcpu.backend == "mujoco" and robust.backend == "mjx"
    assert robust.env_config["privileged_critic"] is True
    # robust and robust_climbable (which robust_faults builds on) differ in the slopes alone,
    # kept to what the mechanism can climb
    full, climb = sc.get_randomization("robust").items, sc.get_randomization("robust_climbable")
    assert [i.scenario for i in full] == [i.scenario for i in climb.items]
    for a, b in zip(full, climb.items, strict=True):
        if a.scenario.name == "slope":
            assert a.ranges["degrees"] == (0.0, 15.0) and b.ranges["degrees"] == (0.0, 8.0)
        else:
            assert a == b
    assert steps_layout(rcpu) == steps_layout(robust)
    assert not rcpu.criterion_check  # its workers would take the two cores from training
    rcpu.validate()
    robust_presets = ("robust", "robust_cpu")
    assert all(PRESETS[p].init_policy is None for p in PRESETS if p not in robust_presets)
    assert all(PRESETS[p].controller_loss == 0 for p in PRESETS if p not in robust_presets)


def test_config_round_trip_and_command_line_keep_the_randomization(capsys):
    cfg = get_preset("robust").replace(randomization="sensing", backend="mujoco")
    cfg.validate()
    assert TrainConfig.from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg
    assert main(["--preset", "robust", "--randomization", "none", "--print-config"]) == 0
    assert json.loads(capsys.readouterr().out)["randomization"] is None
    assert main(["--preset", "smoke", "--randomization", "sensing", "--print-config"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["randomization"] == "sensing" and out["backend"] == "mujoco"


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"randomization": "nope"}, "unknown randomization 'nope'; expected one of"),
        ({"env": "pointmass"}, "randomization needs env=scorpion"),
        ({"randomization": "robust_terrain"}, "scales the terrain per env.*mjx_impl=jax"),
    ],
)
def test_bad_randomization_configs_are_explained(changes, message):
    cfg = get_preset("robust").replace(**changes)
    with pytest.raises(ValueError, match=message):
        cfg.validate()


def test_bad_randomization_on_the_command_line_exits_2(capsys):
    assert main(["--preset", "robust", "--env", "pointmass", "--print-config"]) == 2
    assert "randomization needs env=scorpion" in capsys.readouterr().err
    assert main(["--preset", "robust", "--randomization", "rough", "--print-config"]) == 2
    assert "unknown randomization 'rough'" in capsys.readouterr().err
    ok = ["--preset", "robust", "--randomization", "robust_terrain", "--print-config"]
    assert main([*ok, "--env-config", "mjx_impl=jax"]) == 0


def test_randomization_cost_bench_refuses_bad_input(capsys):
    from scorpion_mjx.bench import randomization_cost

    with pytest.raises(SystemExit) as exc:
        randomization_cost.main(["--randomization", "nope"])
    assert exc.value.code == 2 and "unknown randomization 'nope'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        randomization_cost.main(["--num-envs", "0"])
    assert "must be >= 1" in capsys.readouterr().err


def test_bad_randomizations_are_refused_by_name():
    with pytest.raises(sc.ScenarioError, match="sets fields from the episode's start"):
        sc.Randomization("x", (sc.Uniform(sc.Slope(frame="target"), {"degrees": (0, 5)}),))
    with pytest.raises(sc.ScenarioError, match="more than one latency"):
        sc.Randomization("x", (sc.Uniform(sc.ActionLatency()), sc.Uniform(sc.ActionLatency())))
    with pytest.raises(sc.ScenarioError, match="is empty"):
        sc.Randomization("x", ())
    with pytest.raises(sc.ScenarioError, match="unknown randomization"):
        sc.get_randomization("friction")


@needs_scene
def test_env_refuses_what_it_cannot_draw():
    from scorpion_mjx.envs import EnvConfig, make_env

    with pytest.raises(ValueError, match="MuJoCo Warp cannot"):
        make_env("mjx", randomization="robust_terrain", config=EnvConfig(mjx_impl="warp"))
    with pytest.raises(ValueError, match="brings its own terrain"):
        make_env("mjx", randomization="robust_terrain", scenario="rough")
    with pytest.raises(sc.ScenarioError, match="unknown randomization"):
        make_env("mjx", randomization="nope")


@needs_scene
def test_training_env_is_randomized_and_the_eval_env_nominal():
    from scorpion_mjx.training.runner import make_task, make_training_env, randomization_record

    cfg = get_preset("robust").replace(env_config={"mjx_impl": "jax"})
    task = make_task(cfg)
    assert make_training_env(cfg, task).randomization.name == "robust_faults"
    assert make_training_env(cfg, task, nominal=True).randomization is None
    record = randomization_record(cfg)
    assert record["per"] == "episode" and record["name"] == "robust_faults"
    assert randomization_record(get_preset("fast")) is None
    # near starts are training's: Brax's evals start where the task does
    near = cfg.replace(env_config={"mjx_impl": "jax", "near_start_share": 0.25})
    assert make_training_env(near, task).config.near_start_share == 0.25
    assert make_training_env(near, task, nominal=True).config.near_start_share == 0.0


# ------------------------------------------------------------------- per-episode draws
def _resets(env, keys):
    import jax

    return jax.jit(jax.vmap(lambda k: env.reset(k, forward=False)))(keys)


def _step_through(env, keys, actions):
    """Reset one env per key and step every one through the same ``actions`` (rows)."""
    import jax
    import jax.numpy as jnp

    state = jax.jit(jax.vmap(env.reset))(keys)
    step = jax.jit(jax.vmap(env.step))
    for a in actions:
        state = step(state, jnp.tile(a, (keys.shape[0], 1)))
    return state


@needs_scene
def test_each_env_and_episode_draws_its_own_model_as_the_c_side_builds_it():
    """Four envs' model fields all differ; env 2's equal a C model built from its uniforms
    by the NumPy path; another reset of the same env draws another world."""
    import jax

    from scorpion_mjx.envs import make_env

    env = make_env("mjx", randomization="default")
    robot = env.robot
    state = _resets(env, jax.random.split(jax.random.PRNGKey(3), 4))
    upd = jax.jit(jax.vmap(env.episode_model_updates))(state.info["scenario"])
    floor = robot.floor_geoms[0]
    mu = np.asarray(upd["geom_friction"][:, floor, 0])
    gravity = np.asarray(upd["opt.gravity"])
    mass = np.asarray(upd["body_mass"][:, robot.base_body])
    for values in (mu, gravity[:, 0], mass):
        assert len(np.unique(values)) == 4, values
    assert np.all((mu >= 0.2) & (mu <= 1.5))
    np.testing.assert_allclose(np.linalg.norm(gravity, axis=1), 9.81, rtol=1e-5)

    u2 = np.asarray(state.info["scenario"]["u"][2], np.float64)
    spec = sc.get_randomization("default").items
    m = sc.load_mj_model(scene_path())
    sc.apply_to_mj_model(m, sc.scenarios_from_uniforms(spec, u2))
    for name, c_value in (
        ("geom_friction", m.geom_friction),
        ("opt.gravity", m.opt.gravity),
        ("body_mass", m.body_mass),
        ("actuator_gainprm", m.actuator_gainprm),
        ("geom_margin", m.geom_margin),
    ):
        np.testing.assert_allclose(np.asarray(upd[name][2]), c_value, rtol=2e-5, atol=1e-6)

    again = _resets(env, jax.random.split(jax.random.PRNGKey(4), 4))
    assert not np.allclose(again.info["scenario"]["u"], state.info["scenario"]["u"])


@needs_scene
def test_sensing_draws_act_per_env_like_the_fixed_scenarios():
    """On the C backend (sensing needs no per-env model): an env whose coin gave it latency
    and a drawn yaw drift steps and observes exactly as the fixed ``ActionLatency +
    YawDrift(deg_per_s=drawn)`` scenario; one without latency as ``YawDrift`` alone."""
    import jax
    import jax.numpy as jnp

    from scorpion_mjx.envs import make_env

    r = sc.Randomization(
        "test",
        (
            sc.Uniform(sc.ActionLatency(steps=1), probability=0.5),
            sc.Uniform(sc.YawDrift(), {"deg_per_s": (-5.0, 5.0)}),
        ),
    )
    env = make_env("mujoco", randomization=r)
    keys = jax.random.split(jax.random.PRNGKey(0), 8)
    actions = jnp.array([[1.0, 1.0, 0.5], [1.0, -1.0, -0.5], [0.5, 1.0, 0.0]])

    state = _step_through(env, keys, actions)
    u = np.asarray(state.info["scenario"]["u"])
    late = u[:, 0] < 0.5
    assert late.any() and (~late).any()
    for i in (int(np.argmax(late)), int(np.argmax(~late))):
        drift = sc.YawDrift(deg_per_s=float(-5.0 + u[i, 1] * 10.0))
        fixed = make_env("mujoco", scenario=sc.ActionLatency(steps=1) + drift if late[i] else drift)
        ref = _step_through(fixed, keys[i : i + 1], actions)
        np.testing.assert_allclose(
            state.pipeline_state.qpos[i], ref.pipeline_state.qpos[0], rtol=1e-5, atol=1e-6
        )
        np.testing.assert_allclose(state.obs[i], ref.obs[0], rtol=1e-5, atol=1e-6)
    # and the latency mattered: the late env's first motion differs from an on-time one's
    on_time = make_env("mujoco", scenario=sc.YawDrift(deg_per_s=0.0))
    i = int(np.argmax(late))
    assert not np.allclose(
        state.pipeline_state.qpos[i],
        _step_through(on_time, keys[i : i + 1], actions).pipeline_state.qpos[0],
    )


def test_robust_faults_is_robust_climbable_with_more_drive_faults():
    """Same items as ``robust_climbable`` but for the fault shares, plus one dead band on both
    motors drawn to 1.2 rad/s (past the table's 1.0)."""
    from scorpion_mjx.scenarios import per_episode as pe

    climb = sc.get_randomization("robust_climbable").items
    faults = sc.get_randomization("robust_faults").items
    assert len(faults) == len(climb) + 1
    for a, b in zip(climb, faults, strict=False):
        assert a.scenario == b.scenario and a.ranges == b.ranges
        if a.scenario.name == "weak_motor":
            assert (a.probability, b.probability) == (0.15, pe.FAULTS_WEAK_MOTOR_PROBABILITY)
        elif a.scenario.name == "lost_foot":
            assert (a.probability, b.probability) == (0.04, pe.FAULTS_LOST_FOOT_PROBABILITY)
        else:
            assert a.probability == b.probability
    dead = faults[-1]
    assert dead.scenario == sc.MotorDeadband(side="both")
    assert dead.ranges == {"rad_s": (0.0, 1.2)} and dead.probability == 0.2


@needs_scene
def test_drawn_dead_band_acts_like_the_fixed_scenario():
    """``robust_faults``'s dead band, drawn per env on the C backend: an env whose coin gave
    it the band steps exactly as ``MotorDeadband(side="both", rad_s=drawn)``; one without as
    the nominal env; and the band mattered (small commands)."""
    import jax
    import jax.numpy as jnp

    from scorpion_mjx.envs import make_env

    item = sc.get_randomization("robust_faults").items[-1]
    env = make_env("mujoco", randomization=sc.Randomization("test", (item,)))
    # two envs: one drawn a band wider than every command below (<= 0.3 x 3.5 rad/s = 1.05),
    # one drawn none; the pool's resets say which key drew what
    pool = jax.random.split(jax.random.PRNGKey(0), 512)
    u = np.asarray(jax.jit(jax.vmap(env.reset))(pool).info["scenario"]["u"])
    band, on = u[:, 0] * item.ranges["rad_s"][1], u[:, 1] < item.probability
    wide = on & (band > 1.1)
    assert wide.any() and (~on).any(), u
    pick = np.array([int(np.argmax(wide)), int(np.argmax(~on))])
    keys = pool[pick]
    actions = jnp.array([[0.2, 0.25, 0.0], [0.3, -0.2, 0.0], [0.25, 0.3, 0.0]])

    state = _step_through(env, keys, actions)
    nominal = _step_through(make_env("mujoco"), keys, actions)
    dead = sc.MotorDeadband(side="both", rad_s=float(band[pick[0]]))
    banded = _step_through(make_env("mujoco", scenario=dead), keys[:1], actions)
    qpos = np.asarray(state.pipeline_state.qpos)
    np.testing.assert_allclose(qpos[0], banded.pipeline_state.qpos[0], rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(qpos[1], nominal.pipeline_state.qpos[1], rtol=1e-5, atol=1e-6)
    assert not np.allclose(qpos[0], nominal.pipeline_state.qpos[0])


# ------------------------------------------------------------------------------- slow
@pytest.fixture
def quick_compile():
    """XLA with most optimizations off for the MJX compiles below: on the 2-core CPU here an
    MJX reset + step through the training wrappers compiled in 43 s instead of 75 s, and these
    tests run a handful of steps, so run-time speed does not matter."""
    import jax

    before = jax.config.values["jax_disable_most_optimizations"]
    jax.config.update("jax_disable_most_optimizations", True)
    yield
    jax.config.update("jax_disable_most_optimizations", before)


@needs_scene
@pytest.mark.slow
def test_training_wrapper_steps_per_env_models_and_redraws_at_episode_end(quick_compile):
    """Through the training wrappers: four envs step four worlds (their base mass, friction
    and gravity differ), stay finite, keep their draw inside an episode and get a new one
    when it ends (episodes of 2 steps here)."""
    import jax
    import jax.numpy as jnp

    from scorpion_mjx.envs import make_env
    from scorpion_mjx.training.runner import _training_wrap_fn

    env = make_env("mjx", randomization="robust")
    wrapped = _training_wrap_fn()(env, episode_length=2)
    state = jax.jit(wrapped.reset)(jax.random.split(jax.random.PRNGKey(0), 4))
    step = jax.jit(wrapped.step)
    action = jnp.tile(jnp.array([1.0, -1.0, 0.3]), (4, 1))
    u0 = np.asarray(state.info["scenario"]["u"])
    state = step(state, action)
    np.testing.assert_array_equal(np.asarray(state.info["scenario"]["u"]), u0)
    state = step(state, action)  # the episodes end here: each env draws again
    u1 = np.asarray(state.info["scenario"]["u"])
    assert np.all(np.any(u1 != u0, axis=1))
    upd = jax.vmap(env.episode_model_updates)(state.info["scenario"])
    assert len(np.unique(np.asarray(upd["body_mass"][:, env.robot.base_body]))) == 4
    assert len(np.unique(np.asarray(upd["opt.gravity"][:, 2]))) == 4
    assert np.all(np.isfinite(np.asarray(state.pipeline_state.qpos)))
    assert np.all(np.isfinite(np.asarray(state.obs)))


@needs_scene
@pytest.mark.slow
def test_tiny_robust_run_on_the_cpu_records_its_randomization(tmp_path, quick_compile):
    """The robust preset's wiring end to end on the CPU: PPO through the randomized MJX env
    (4 envs, 80 env steps), a checkpoint, policy.npz whose metadata says it was trained
    randomized, config.json with every item of the randomization."""
    from scorpion_mjx.policy import Policy
    from scorpion_mjx.training.runner import run_training

    cfg = tiny_run_config(get_preset("robust"), tmp_path)
    result = run_training(cfg, run_dir=tmp_path / "run")
    assert result.env_steps == 80 and result.policy_path is not None
    record = json.loads((tmp_path / "run" / "config.json").read_text())
    assert record["train"]["randomization"] == "robust_faults"
    items = record["randomization"]["items"]
    assert record["randomization"]["per"] == "episode"
    assert len(items) == len(sc.get_randomization("robust_faults").items)
    assert items[0]["scenario"].startswith("friction(") and items[0]["ranges"] == {"mu": [0.2, 1.5]}
    meta = Policy.load(result.policy_path).metadata
    assert meta["randomized"] is True and meta["randomization"]["name"] == "robust_faults"
    assert meta["preset"] == "robust"


@needs_scene
@needs_warp
@pytest.mark.slow
def test_mujoco_warp_steps_each_envs_own_drawn_fields(quick_compile):
    """The robust preset runs on MuJoCo Warp on a GPU: four envs on 15 deg slopes of four
    drawn directions, 10 control steps standing still, on Warp (CPU build) and on the JAX
    implementation. If Warp ignored the per-env fields (or used one env's for all), its run
    would be closer to its nominal run than to the JAX run of the same draws; it is not."""
    import jax
    import jax.numpy as jnp

    from scorpion_mjx.envs import EnvConfig, make_env
    from scorpion_mjx.training.runner import _training_wrap_fn

    steep = sc.Randomization(
        "steep",
        (
            sc.Uniform(
                sc.Slope(frame="world"), {"degrees": (14.9, 15.0), "azimuth_deg": (-180.0, 180.0)}
            ),
        ),
    )

    def base_after(impl, randomization):
        cfg = EnvConfig(mjx_impl=impl, warp_worlds=4) if impl == "warp" else EnvConfig()
        env = make_env("mjx", randomization=randomization, config=cfg)
        wrapped = _training_wrap_fn()(env, episode_length=500)
        state = jax.jit(wrapped.reset)(jax.random.split(jax.random.PRNGKey(0), 4))
        step = jax.jit(wrapped.step)
        for _ in range(10):
            state = step(state, jnp.zeros((4, 3)))
        qpos = np.asarray(state.pipeline_state.qpos)
        assert np.all(np.isfinite(qpos))
        return qpos[:, :3]

    warp, warp_nominal, jax_run = (
        base_after("warp", steep),
        base_after("warp", None),
        base_after("jax", steep),
    )
    to_jax = np.abs(warp - jax_run).max(axis=1)
    to_nominal = np.abs(warp - warp_nominal).max(axis=1)
    assert np.all(to_jax < to_nominal), (to_jax, to_nominal)
