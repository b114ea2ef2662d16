"""Damaged, missing and mismatched policy files give a PolicyFileError naming the problem."""

from __future__ import annotations

import json

import numpy as np
import pytest

from scorpion_mjx.policy import Policy, PolicyFileError
from scorpion_mjx.task import TaskConfig


def _policy(obs=5, act=3, hidden=(128, 64), task=None):
    rng = np.random.default_rng(0)
    sizes = [obs, *hidden, 2 * act]
    kernels = [rng.normal(size=(a, b)) * 0.3 for a, b in zip(sizes[:-1], sizes[1:], strict=True)]
    biases = [rng.normal(size=b) * 0.1 for b in sizes[1:]]
    meta = {
        "activation": "tanh",
        "observation_size": obs,
        "action_size": act,
        "hidden_sizes": list(hidden),
        "task_config": (task or TaskConfig()).to_dict(),
    }
    return Policy(kernels, biases, rng.normal(size=obs), rng.uniform(0.5, 2, size=obs), meta)


@pytest.fixture()
def good(tmp_path):
    path = tmp_path / "policy.npz"
    _policy().save(path)
    return path


def _arrays(path):
    with np.load(path, allow_pickle=False) as d:
        return {k: np.array(d[k]) for k in d.files}


def _rewrite(path, arrays):
    np.savez(path, **arrays)
    return path


def test_good_file_loads(good):
    pol = Policy.load(good)
    assert pol(np.zeros(5)).shape == (3,)


def test_missing_file(tmp_path):
    with pytest.raises(PolicyFileError, match="not found"):
        Policy.load(tmp_path / "nope.npz")


def test_directory_instead_of_file(tmp_path):
    with pytest.raises(PolicyFileError, match="directory.*--export"):
        Policy.load(tmp_path)


def test_truncated_file(good):
    data = good.read_bytes()
    good.write_bytes(data[: len(data) // 2])
    with pytest.raises(PolicyFileError, match="corrupt or truncated"):
        Policy.load(good)


def test_garbage_file(good):
    good.write_bytes(b"this is not a zip file at all" * 10)
    with pytest.raises(PolicyFileError, match="corrupt or truncated"):
        Policy.load(good)


def test_missing_key(good):
    arrays = _arrays(good)
    del arrays["policy/hidden_1/bias"]
    with pytest.raises(PolicyFileError, match=r"missing keys \['policy/hidden_1/bias'\]"):
        Policy.load(_rewrite(good, arrays))


def test_unexpected_key(good):
    arrays = _arrays(good)
    arrays["policy/hidden_3/kernel"] = np.zeros((2, 2))
    with pytest.raises(PolicyFileError, match="unexpected keys"):
        Policy.load(_rewrite(good, arrays))


def test_no_metadata(good):
    arrays = _arrays(good)
    del arrays["metadata"]
    with pytest.raises(PolicyFileError, match="no 'metadata'"):
        Policy.load(_rewrite(good, arrays))


def test_metadata_not_json(good):
    arrays = _arrays(good)
    arrays["metadata"] = np.asarray("{not json")
    with pytest.raises(PolicyFileError, match="not valid JSON"):
        Policy.load(_rewrite(good, arrays))


def test_wrong_format_version(good):
    arrays = _arrays(good)
    meta = json.loads(str(arrays["metadata"]))
    meta["format_version"] = 99
    arrays["metadata"] = np.asarray(json.dumps(meta))
    with pytest.raises(PolicyFileError, match="format version 99"):
        Policy.load(_rewrite(good, arrays))


def test_wrong_bias_shape(good):
    arrays = _arrays(good)
    arrays["policy/hidden_0/bias"] = np.zeros(127)
    with pytest.raises(PolicyFileError, match=r"hidden_0/bias has shape \(127,\)"):
        Policy.load(_rewrite(good, arrays))


def test_layers_do_not_chain(good):
    arrays = _arrays(good)
    arrays["policy/hidden_1/kernel"] = np.zeros((100, 64))
    with pytest.raises(PolicyFileError, match="layer before outputs 128"):
        Policy.load(_rewrite(good, arrays))


def test_wrong_normaliser_shape(good):
    arrays = _arrays(good)
    arrays["normalizer/mean"] = np.zeros(6)
    with pytest.raises(PolicyFileError, match=r"normalizer/mean has shape \(6,\)"):
        Policy.load(_rewrite(good, arrays))


def test_nonpositive_std(good):
    arrays = _arrays(good)
    arrays["normalizer/std"][2] = 0.0
    with pytest.raises(PolicyFileError, match="std has entries <= 0"):
        Policy.load(_rewrite(good, arrays))


def test_nan_weights(good):
    arrays = _arrays(good)
    arrays["policy/hidden_2/kernel"][0, 0] = np.nan
    with pytest.raises(PolicyFileError, match="hidden_2/kernel holds NaN"):
        Policy.load(_rewrite(good, arrays))


def test_obs_size_vs_task_config(tmp_path):
    # 5 inputs but the recorded task uses the 6-dim sin/cos-yaw observation.
    arrays = _policy().arrays()
    meta = {
        "format": "scorpion_mjx.policy",
        "format_version": 1,
        "activation": "tanh",
        "observation_size": 5,
        "action_size": 3,
        "hidden_sizes": [128, 64],
        "task_config": TaskConfig(observation="sincos_yaw").to_dict(),
    }
    path = _rewrite(tmp_path / "p.npz", {**arrays, "metadata": np.asarray(json.dumps(meta))})
    with pytest.raises(
        PolicyFileError,
        match="takes 5 observations but its task config "
        r"\(observation='sincos_yaw'\) produces 6",
    ):
        Policy.load(path)


def test_obs_size_vs_caller(good):
    with pytest.raises(PolicyFileError, match="caller's task has 6"):
        Policy.load(good, expected_observation_size=6)


def test_metadata_sizes_disagree_with_arrays(good):
    arrays = _arrays(good)
    meta = json.loads(str(arrays["metadata"]))
    meta["action_size"] = 2
    arrays["metadata"] = np.asarray(json.dumps(meta))
    with pytest.raises(PolicyFileError, match="action_size 2"):
        Policy.load(_rewrite(good, arrays))


def test_invalid_task_config(good):
    arrays = _arrays(good)
    meta = json.loads(str(arrays["metadata"]))
    meta["task_config"] = {"no_such_field": 1}
    arrays["metadata"] = np.asarray(json.dumps(meta))
    with pytest.raises(PolicyFileError, match="not a valid TaskConfig"):
        Policy.load(_rewrite(good, arrays))


def test_recorded_library_version_is_the_installed_one():
    """The version a policy records is the package's single copy, which pip also installed."""
    from importlib import metadata

    import scorpion_mjx
    from scorpion_mjx.export import library_versions

    assert library_versions()["scorpion_mjx"] == scorpion_mjx.__version__
    assert metadata.version("scorpion_mjx") == scorpion_mjx.__version__
