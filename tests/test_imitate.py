"""Behaviour cloning of a controller into a policy file (``training/imitate.py``): the recorded
labels are the controller's clean actions, the fit reproduces a known function, and the file it
writes is an ordinary policy that ``--init-policy`` takes."""

from __future__ import annotations

import numpy as np
import pytest
from markers import needs_scene

from scorpion_mjx import task
from scorpion_mjx.policy import Policy
from scorpion_mjx.training import imitate


def test_bad_configs_are_refused_naming_the_field():
    with pytest.raises(ValueError, match="observation='pixels'"):
        imitate.ImitationConfig(observation="pixels")
    with pytest.raises(ValueError, match="perturb_p=1.5"):
        imitate.ImitationConfig(perturb_p=1.5)
    with pytest.raises(ValueError, match="scenarios must not be empty"):
        imitate.ImitationConfig(scenarios=())
    with pytest.raises(ValueError, match="exploration_std"):
        imitate.ImitationConfig(exploration_std=0.0)
    assert imitate.main(["--out", "x.npz", "--steps", "0"]) == 2


def test_fit_reproduces_a_known_policy_and_sets_the_exploration_scale():
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(4000, 4))
    w = rng.normal(size=(4, 3)) * 0.6
    actions = np.tanh(obs @ w)
    cfg = imitate.ImitationConfig(hidden_sizes=(32,), fit_steps=600, batch_size=512)
    policy, rms = imitate.fit(obs, actions, cfg)
    assert rms < 0.05
    fresh = rng.normal(size=(200, 4))
    assert np.sqrt(np.mean((policy(fresh) - np.tanh(fresh @ w)) ** 2)) < 0.08
    head = policy.biases[-1][3:]
    np.testing.assert_allclose(np.log1p(np.exp(head)) + 0.001, cfg.exploration_std, rtol=1e-9)
    assert policy.metadata["normalizer_count"] == cfg.normalizer_count
    with pytest.raises(ValueError, match="non-finite"):
        imitate.fit(np.full((10, 4), np.nan), np.zeros((10, 3)), cfg)
    with pytest.raises(ValueError, match="do not pair up"):
        imitate.fit(obs[:10], actions[:9], cfg)


@needs_scene
def test_recorded_labels_are_the_controllers_and_the_file_starts_a_run(tmp_path):
    from scorpion_mjx.evaluation.controllers import HeadingController
    from scorpion_mjx.training.init_policy import restore_params_from_policy

    cfg = imitate.ImitationConfig(
        scenarios=("nominal", "weak_motor_left"), runs_per_scenario=1, steps=30, fit_steps=50
    )
    obs, labels = imitate.record(cfg)
    assert obs.shape == (60, 4) and labels.shape == (60, 3)
    controller = HeadingController(task.TaskConfig(observation="heading_frame"))
    np.testing.assert_allclose(labels, controller(obs), atol=1e-12)
    policy, _ = imitate.fit(obs, labels, cfg)
    path = tmp_path / "bc.npz"
    policy.save(path)
    loaded = Policy.load(path)
    np.testing.assert_allclose(loaded(obs), policy(obs))
    normalizer, params, _ = restore_params_from_policy(
        path,
        observation_size=4,
        action_size=3,
        hidden_sizes=(128, 64),
        activation="tanh",
        observation="heading_frame",
    )
    assert params["params"]["hidden_2"]["kernel"].shape == (64, 6)
    assert int(normalizer.count.lo) == cfg.normalizer_count  # the statistics stay put


def test_imitate_as_init_policy_is_validated():
    from scorpion_mjx.training.presets import IMITATE, get_preset

    get_preset("robust").replace(init_policy=IMITATE).validate()
    with pytest.raises(ValueError, match="init_policy=imitate needs env=scorpion"):
        get_preset("smoke").replace(env="pointmass", init_policy=IMITATE).validate()


@needs_scene
@pytest.mark.slow
def test_a_run_started_by_imitation_fits_it_keeps_it_and_starts_from_it(tmp_path, monkeypatch):
    """``init_policy="imitate"``: the run fits the imitation (here a tiny one) before PPO,
    keeps it in the run directory, and its policy starts from it (80 env steps barely move the
    imitation's observation statistics, held by its normaliser count)."""
    import functools
    import json

    from tiny_runs import tiny_run_config

    from scorpion_mjx.training.presets import IMITATE, get_preset
    from scorpion_mjx.training.runner import CONFIG_NAME, IMITATION_POLICY_NAME, run_training

    tiny = functools.partial(
        imitate.ImitationConfig,
        scenarios=("nominal",),
        runs_per_scenario=1,
        steps=40,
        fit_steps=50,
    )
    monkeypatch.setattr(imitate, "ImitationConfig", tiny)
    cfg = tiny_run_config(
        get_preset("robust_cpu"), tmp_path, init_policy=IMITATE, randomization=None
    )
    result = run_training(cfg, run_dir=tmp_path / "run")
    start = Policy.load(tmp_path / "run" / IMITATION_POLICY_NAME)
    assert start.metadata["imitated"]["samples"] == 40
    # imitate's own seed, not the run's: the run's seed varies PPO alone
    assert start.metadata["imitated"]["config"]["seed"] == imitate.ImitationConfig().seed
    trained = Policy.load(result.policy_path)
    np.testing.assert_allclose(trained.obs_mean, start.obs_mean, atol=1e-6)
    np.testing.assert_allclose(trained.obs_std, start.obs_std, rtol=1e-4)
    assert not np.allclose(trained.kernels[0], start.kernels[0])  # and PPO moved it
    saved = json.loads((tmp_path / "run" / CONFIG_NAME).read_text())
    assert saved["train"]["init_policy"] == IMITATE
