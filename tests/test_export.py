"""ONNX and C exports compute what ``Policy`` computes (to 1e-5) and say what to feed them.

The ONNX model runs in onnxruntime (skipped without the ``[onnx]`` extra); the C header is
compiled by the system C compiler with ``-std=c99 -pedantic -Wall -Wextra -Werror`` into a
shared library called through ctypes (``scorpion_mjx.export.check``; skipped without a
compiler). The reference is always ``Policy`` itself, in float64.
"""

from __future__ import annotations

import json
import os
import re
import subprocess

import numpy as np
import pytest

from scorpion_mjx import task
from scorpion_mjx.export.c_header import c_header
from scorpion_mjx.export.check import (
    CFLAGS,
    c_compiler,
    compile_c_header,
    onnx_actions,
    sample_observations,
)
from scorpion_mjx.export.metadata import deployment_metadata, describe
from scorpion_mjx.policy import Policy

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHIPPED = os.path.join(ROOT, "models", "policies", "scorpion_ppo.npz")
DOCS = os.path.join(ROOT, "docs", "export.md")
TOL = 1e-5
ACTIVATIONS = ("tanh", "relu", "swish", "elu", "linear")
CC = c_compiler()
needs_cc = pytest.mark.skipif(CC is None, reason="no C compiler (gcc or cc) on PATH")


def random_policy(activation="tanh", obs=5, hidden=(32, 16), seed=0, task_config=None):
    """A policy with normaliser stats of several scales and actions spanning tanh's range."""
    rng = np.random.default_rng(seed)
    sizes = [obs, *hidden, 6]
    shapes = zip(sizes[:-1], sizes[1:], strict=True)
    kernels = [rng.normal(size=(a, b)) * 1.5 / np.sqrt(a) for a, b in shapes]
    biases = [rng.normal(size=b) * 0.2 for b in sizes[1:]]
    cfg = task_config or task.TaskConfig(observation={4: "heading_frame", 5: "paper"}[obs])
    meta = {
        "activation": activation,
        "observation_size": obs,
        "action_size": 3,
        "hidden_sizes": list(hidden),
        "task_config": cfg.to_dict(),
    }
    mean = rng.normal(size=obs)
    std = rng.uniform(0.05, 2.0, size=obs)
    return Policy(kernels, biases, mean, std, meta)


def observations(policy: Policy, n: int = 2000, seed: int = 1) -> np.ndarray:
    return sample_observations(policy, n, seed)


@pytest.fixture(scope="module")
def shipped() -> Policy:
    return Policy.load(SHIPPED)


# --- metadata ---------------------------------------------------------------------------------
def test_metadata_is_the_task_config_of_the_policy():
    cfg = task.TaskConfig(
        observation="sincos_yaw", motor_speed_scale=2.0, tail_scale=0.5, tail_offset=0.25
    )
    pol = random_policy(obs=6, task_config=cfg)
    meta = deployment_metadata(pol)
    assert meta["observation_kind"] == "sincos_yaw"
    assert [o["name"] for o in meta["observation"]] == [
        f.name for f in task.observation_fields(cfg)
    ]
    np.testing.assert_allclose([o["normalizer_std"] for o in meta["observation"]], pol.obs_std)
    assert [(a["scale"], a["offset"]) for a in meta["action"]] == [
        (2.0, 0.0),
        (2.0, 0.0),
        (0.5, 0.25),
    ]
    text = describe(pol)
    assert "rad/s = 2 * a" in text and "rad = 0.5 * a + 0.25" in text
    assert "sin_yaw" in text and "TaskConfig.observation = 'sincos_yaw'" in text
    json.dumps(meta)  # JSON-ready as it is


def test_metadata_of_the_shipped_policy(shipped):
    text = describe(shipped)
    for line in (
        "TaskConfig.observation = 'heading_frame'",
        "[0] target_forward",
        "[3] pitch",
        "motor_left   left crank speed: rad/s = 3.5 * a",
        "tail servo angle: rad = 0.365 * a - 0.105  (range [-0.47, 0.26] rad)",
        "Control period: 0.1 s",
    ):
        assert line in text, line


def test_metadata_without_a_task_config_says_so():
    pol = random_policy()
    pol.metadata.pop("task_config")
    meta = deployment_metadata(pol)
    assert meta["observation_kind"] is None and meta["action"] is None
    assert "not recorded" in describe(pol)


# --- ONNX -------------------------------------------------------------------------------------
def _onnx_run(policy: Policy, obs: np.ndarray, tmp_path) -> tuple[np.ndarray, object]:
    pytest.importorskip("onnx", reason="ONNX export needs the [onnx] extra (pip install onnx)")
    pytest.importorskip("onnxruntime", reason="the ONNX check needs onnxruntime ([onnx] extra)")
    import onnx

    from scorpion_mjx.export import export_policy

    path = tmp_path / "policy.onnx"
    export_policy(policy, path, "onnx")
    return onnx_actions(path, obs), onnx.load(str(path))


@pytest.mark.parametrize("activation", ACTIVATIONS)
def test_onnx_matches_policy(activation, tmp_path):
    pol = random_policy(activation, seed=ACTIVATIONS.index(activation))
    obs = observations(pol)
    got, model = _onnx_run(pol, obs, tmp_path)
    want = pol(obs)
    assert got.shape == want.shape and got.dtype == np.float32
    assert np.abs(want).max() > 0.9 and np.abs(want).min() < 0.1  # tanh's range, not a corner
    np.testing.assert_allclose(got, want, rtol=0, atol=TOL)
    one, _ = _onnx_run(pol, obs[:1], tmp_path)  # a batch of one
    np.testing.assert_allclose(one[0], want[0], rtol=0, atol=TOL)
    assert model.opset_import[0].version == 17


def test_onnx_of_the_shipped_policy(shipped, tmp_path):
    obs = observations(shipped)
    got, model = _onnx_run(shipped, obs, tmp_path)
    np.testing.assert_allclose(got, shipped(obs), rtol=0, atol=TOL)
    props = {p.key: p.value for p in model.metadata_props}
    fields = task.observation_fields(task.TaskConfig(observation="heading_frame"))
    assert props["observation_kind"] == "heading_frame"
    assert props["observation_names"].split(",") == [f.name for f in fields]
    assert props["action_names"] == "M_L,M_R,T"
    assert "tail: rad = 0.365 * a - 0.105" in props["action_controls"]
    meta = json.loads(props["scorpion_mjx.deployment"])
    assert meta == json.loads(json.dumps(deployment_metadata(shipped)))
    assert model.doc_string == describe(shipped)
    assert [i.name for i in model.graph.input] == ["observation"]


def test_onnx_export_without_onnx_names_the_extra(monkeypatch, tmp_path):
    import sys

    from scorpion_mjx.export import ExportError, export_policy

    monkeypatch.setitem(sys.modules, "onnx", None)  # `import onnx` raises ImportError
    with pytest.raises(ExportError, match=r"scorpion_mjx\[onnx\]"):
        export_policy(random_policy(), tmp_path / "p.onnx", "onnx")
    assert not (tmp_path / "p.onnx").exists()


# --- C ----------------------------------------------------------------------------------------
def _c_policy(policy: Policy, tmp_path):
    """``scorpion_policy`` of the generated header, compiled into a shared library."""
    (tmp_path / "policy.h").write_text(c_header(policy))
    return compile_c_header(tmp_path / "policy.h", tmp_path)


@needs_cc
@pytest.mark.parametrize("activation", ACTIVATIONS)
def test_c_header_matches_policy(activation, tmp_path):
    pol = random_policy(activation, seed=10 + ACTIVATIONS.index(activation))
    obs = observations(pol)
    want = pol(obs)
    assert np.abs(want).max() > 0.9 and np.abs(want).min() < 0.1
    np.testing.assert_allclose(_c_policy(pol, tmp_path)(obs), want, rtol=0, atol=TOL)


@needs_cc
def test_c_header_of_the_shipped_policy(shipped, tmp_path):
    obs = observations(shipped)
    np.testing.assert_allclose(_c_policy(shipped, tmp_path)(obs), shipped(obs), rtol=0, atol=TOL)
    text = (tmp_path / "policy.h").read_text()
    assert "#ifndef SCORPION_POLICY_H" in text and "#include <math.h>" in text
    assert "#include <stdlib.h>" not in text and "malloc" not in text
    comment = text[: text.index("*/")]
    assert "[0] target_forward" in comment and "rad/s = 3.5 * a" in comment
    assert "#define SCORPION_POLICY_ACTION_SCALE_INIT { 3.5f, 3.5f, 0.365f }" in text
    assert len(re.findall(r"^static const float ", text, re.M)) == 2 + 2 * 3


def _docs_c_snippet() -> str:
    blocks = re.findall(r"```c\n(.*?)```", open(DOCS).read(), re.S)
    assert len(blocks) == 1, "docs/export.md shows one C example"
    return blocks[0]


@needs_cc
def test_the_c_example_in_the_docs_runs(shipped, tmp_path):
    """The docs' C snippet, with the header included twice, against ``Policy``."""
    (tmp_path / "policy.h").write_text(c_header(shipped))
    (tmp_path / "main.c").write_text('#include "policy.h"\n' + _docs_c_snippet())
    exe = tmp_path / "example"
    res = subprocess.run(
        [CC, *CFLAGS, str(tmp_path / "main.c"), "-o", str(exe), "-lm"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr
    out = subprocess.run([str(exe)], capture_output=True, text=True, timeout=30, check=True).stdout
    rows = re.findall(r"action\[(\d)\] = (\S+) -> control (\S+)", out)
    assert len(rows) == 3, out
    obs = np.array(re.search(r"obs\[\w*\] = \{(.*?)\}", _docs_c_snippet()).group(1).split(","))
    obs = np.array([float(v.strip().rstrip("f")) for v in obs], dtype=np.float32)
    action = shipped(obs)
    controls = task.action_to_controls(action, task.TaskConfig(**shipped.task_config), np)
    np.testing.assert_allclose([float(r[1]) for r in rows], action, atol=TOL)
    np.testing.assert_allclose([float(r[2]) for r in rows], controls, atol=1e-5)
