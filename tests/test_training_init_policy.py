"""``--init-policy``: a run started from a policy file acts as the file does, and a file that
does not fit the run is refused before training, with the reason, leaving no run behind."""

from __future__ import annotations

import numpy as np
import pytest

from scorpion_mjx.paths import models_dir
from scorpion_mjx.policy import Policy
from scorpion_mjx.training.cli import main
from scorpion_mjx.training.init_policy import (
    InitPolicyError,
    check_fits,
    restore_params_from_policy,
)

SHIPPED = models_dir() / "policies" / "scorpion_ppo.npz"
needs_policy = pytest.mark.skipif(not SHIPPED.exists(), reason="needs the shipped policy")
FITS = dict(
    observation_size=4,
    action_size=3,
    hidden_sizes=(128, 64),
    activation="tanh",
    observation="heading_frame",
)


@needs_policy
def test_restored_params_act_as_the_policy_file_in_brax():
    """Brax's deterministic inference on the restored (normaliser, policy) equals the NumPy
    policy of the file, observations far from the mean included."""
    import jax
    import jax.numpy as jnp
    from brax.training.acme import running_statistics
    from brax.training.agents.ppo import networks as ppo_networks

    policy = Policy.load(SHIPPED)
    normalizer, params, value = restore_params_from_policy(SHIPPED, **FITS)
    assert value is None
    nets = ppo_networks.make_ppo_networks(
        policy.observation_size,
        policy.action_size,
        preprocess_observations_fn=running_statistics.normalize,
        policy_hidden_layer_sizes=(128, 64),
        value_hidden_layer_sizes=(128, 64),
        activation=jax.nn.tanh,
    )
    act = ppo_networks.make_inference_fn(nets)((normalizer, params), deterministic=True)
    obs = np.random.default_rng(0).normal(size=(16, policy.observation_size)) * 2.0
    got, _ = act(jnp.asarray(obs, jnp.float32), jax.random.PRNGKey(0))
    np.testing.assert_allclose(np.asarray(got), policy(obs), atol=2e-5)
    assert int(normalizer.count.lo) == int(policy.metadata["training_env_steps"])


@needs_policy
@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"observation_size": 7}, "observation size 4, the run's is 7"),
        ({"hidden_sizes": (256, 128)}, r"hidden sizes \[128, 64\].*\[256, 128\]"),
        ({"activation": "relu"}, "activation tanh, the run's is relu"),
        ({"observation": "paper"}, "trained on observation='heading_frame'.*'paper'"),
    ],
)
def test_a_policy_that_does_not_fit_the_run_is_refused(change, message):
    with pytest.raises(InitPolicyError, match=message):
        check_fits(Policy.load(SHIPPED), **{**FITS, **change})


def test_missing_or_corrupt_files_are_refused(tmp_path):
    with pytest.raises(InitPolicyError, match="--init-policy"):
        restore_params_from_policy(tmp_path / "none.npz", **FITS)
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    with pytest.raises(InitPolicyError, match="--init-policy"):
        restore_params_from_policy(bad, **FITS)


@needs_policy
def test_command_line_refuses_before_making_a_run(tmp_path, capsys):
    run = tmp_path / "run"
    args = ["--preset", "smoke", "--run-dir", str(run), "--no-evaluate"]
    assert main([*args, "--init-policy", str(tmp_path / "none.npz")]) == 2
    assert "no policy file at" in capsys.readouterr().err
    # the smoke preset observes what the paper's policy did; the shipped one the heading frame
    assert main([*args, "--init-policy", str(SHIPPED)]) == 2
    assert "trained on observation='heading_frame'" in capsys.readouterr().err
    assert not run.exists()
