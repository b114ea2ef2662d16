"""Per-episode model randomization on the C MuJoCo backend (``envs.episode_models``).

Each env of a batch steps its own ``MjModel``: the env's step must equal ``mujoco.rollout`` on
a C model built from that env's uniforms by the NumPy path the scenario table uses
(``scenarios_from_uniforms`` + ``apply_to_mj_model``), and a model rebuilt for a new draw
must start from the base model, never from the last draw.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest
from markers import needs_scene

from scorpion_mjx import scenarios as sc
from scorpion_mjx.envs.episode_models import EpisodeModels
from scorpion_mjx.paths import scene_path

FIELDS = ("geom_friction", "opt.gravity", "body_mass", "body_ipos", "site_pos", "actuator_gainprm")


def _field(m, name):
    obj = m
    for part in name.split("."):
        obj = getattr(obj, part)
    return np.array(obj, copy=True)


@pytest.fixture(scope="module")
def base_model():
    return sc.load_mj_model(scene_path())


@needs_scene
def test_a_rebuilt_model_starts_from_the_base_not_the_last_draw(base_model):
    spec = sc.get_randomization("default").items
    robot = sc.RobotIndex.of(base_model)
    before = {n: _field(base_model, n) for n in FIELDS}
    models = EpisodeModels(base_model, spec, robot)
    rng = np.random.default_rng(0)
    u1, u2 = rng.uniform(size=(2, models.size))
    u1[-8:] = 0.0  # every lost-foot coin applied in draw 1 (geom margins and friction)
    first = {n: _field(models.rebuild(0, u1), n) for n in FIELDS}
    models.rebuild(0, u2)
    again = models.rebuild(0, u1)
    for n in FIELDS:
        np.testing.assert_array_equal(_field(again, n), first[n], err_msg=n)
        np.testing.assert_array_equal(_field(base_model, n), before[n], err_msg=n)
    # draw 1 as the scenario table builds it: a fresh C model with its concrete scenarios
    ref = copy.deepcopy(base_model)
    sc.apply_to_mj_model(ref, sc.scenarios_from_uniforms(spec, u1))
    for n in (*FIELDS, "geom_margin", "body_subtreemass", "body_inertia"):
        np.testing.assert_array_equal(_field(again, n), _field(ref, n), err_msg=n)


@needs_scene
def test_models_are_rebuilt_only_where_the_draw_changed(base_model):
    spec = sc.get_randomization("default").items
    models = EpisodeModels(base_model, spec, sc.RobotIndex.of(base_model))
    u = np.random.default_rng(1).uniform(size=(3, models.size))
    first = models.models_for(u)
    assert models.rebuilds == 3 and len({id(m) for m in first}) == 3
    models.models_for(u)
    assert models.rebuilds == 3
    u[1] = np.random.default_rng(2).uniform(size=models.size)
    models.models_for(u)
    assert models.rebuilds == 4
    with pytest.raises(ValueError, match=r"shape \(batch, \d+\)"):
        models.models_for(u[:, :-1])
    bad = u.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="not finite"):
        models.models_for(bad)


@needs_scene
def test_each_c_env_steps_the_model_of_its_draw():
    """Three envs of a randomized C MuJoCo batch, one control step: each equals
    ``mujoco.rollout`` on the C model the NumPy path builds from its uniforms, and differs
    from the nominal model's step."""
    import jax
    import jax.numpy as jnp

    from scorpion_mjx.envs import make_env
    from scorpion_mjx.envs.physics_mujoco import MujocoPhysics

    env = make_env("mujoco", randomization="default")
    assert env.physics.episode_models is not None
    spec = env.randomization.items
    s0 = jax.jit(jax.vmap(env.reset))(jax.random.split(jax.random.PRNGKey(5), 3))
    actions = jnp.array([[1.0, 1.0, 0.0], [1.0, -0.5, 0.3], [-0.2, 1.0, -1.0]])
    s1 = jax.jit(jax.vmap(env.step))(s0, actions)
    phys0 = np.asarray(s0.pipeline_state.physics, np.float64)
    ctrl = np.asarray(s1.pipeline_state.ctrl, np.float64)
    nominal = MujocoPhysics(env.mj_model, env.substeps, nthread=1)
    for i in range(3):
        u = np.asarray(s0.info["scenario"]["u"][i], np.float64)
        m = copy.deepcopy(env.mj_model)
        sc.apply_to_mj_model(m, sc.scenarios_from_uniforms(spec, u))
        ref = MujocoPhysics(m, env.substeps, nthread=1).rollout(phys0[i : i + 1], ctrl[i : i + 1])
        got = np.asarray(s1.pipeline_state.physics[i], np.float64)
        np.testing.assert_allclose(got, ref[0], rtol=1e-5, atol=1e-6)
        flat = nominal.rollout(phys0[i : i + 1], ctrl[i : i + 1])[0]
        assert not np.allclose(got, flat, rtol=1e-5, atol=1e-6)


@needs_scene
def test_uniforms_and_per_env_models_go_together(base_model):
    import jax.numpy as jnp

    from scorpion_mjx.envs.physics_mujoco import MujocoPhysics

    phys = MujocoPhysics(base_model, 2, nthread=1)
    s = phys.init(jnp.zeros(base_model.nq), jnp.zeros(base_model.nv), jnp.zeros(base_model.nu))
    with pytest.raises(ValueError, match="go together"):
        phys.step(s, jnp.zeros(base_model.nu), episode_u=jnp.zeros(3))
    with pytest.raises(ValueError, match="no episode_models"):
        phys.rollout(
            np.zeros((1, phys.layout.size)), np.zeros((1, base_model.nu)), np.zeros((1, 3))
        )


@needs_scene
@pytest.mark.parametrize("scenario", [None, "rough"])
def test_the_texture_free_model_is_the_same_physics_in_a_fraction_of_the_memory(scenario):
    """The C backend's per-env models are built without the render-only textures; stepping
    them must give bitwise the states of the full scene (flat and heightfield terrain)."""
    import mujoco
    import mujoco.rollout

    full = sc.load_mj_model(scene_path(), sc.get(scenario))
    bare = sc.load_mj_model(scene_path(), sc.get(scenario), textures=False)
    assert full.ntexdata > 0 and bare.ntexdata == 0
    assert bare.nbuffer < full.nbuffer / 5
    d = mujoco.MjData(full)
    mujoco.mj_resetDataKeyframe(full, d, 0)
    mujoco.mj_forward(full, d)
    nstate = mujoco.mj_stateSize(full, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    x0 = np.empty(nstate)
    mujoco.mj_getState(full, d, x0, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    ctrl = np.random.default_rng(3).uniform(-1, 1, size=(1, 300, full.nu))
    ctrl *= full.actuator_ctrlrange[:, 1]
    out = [mujoco.rollout.rollout(m, mujoco.MjData(m), x0[None], ctrl)[0] for m in (full, bare)]
    np.testing.assert_array_equal(out[1], out[0])


@needs_scene
def test_a_randomized_c_env_keeps_its_per_env_models_texture_free():
    from scorpion_mjx.envs import make_env
    from scorpion_mjx.envs.physics_mujoco import MujocoPhysics

    env = make_env("mujoco", randomization="default")
    assert env.mj_model.ntexdata > 0  # the env's own model still renders
    assert env.physics.episode_models.base.ntexdata == 0
    # the robot without the scene's floor: one geom fewer, so it cannot share the MjData
    tiny = sc.load_mj_model(scene_path().with_name("scorpion.xml"))
    with pytest.raises(ValueError, match="differs from the batch model"):
        MujocoPhysics(
            env.mj_model,
            env.substeps,
            nthread=1,
            episode_models=EpisodeModels(tiny, env.randomization.items, env.robot),
        )
