"""Crash-safe checkpoints, damaged-checkpoint fallback, and checkpoint -> policy.npz export."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from brax.training.agents.ppo import checkpoint as ppo_checkpoint
from test_policy_inference import ROOT, make_brax_policy

from scorpion_mjx.export import export_checkpoint
from scorpion_mjx.policy import Policy
from scorpion_mjx.task import TaskConfig
from scorpion_mjx.training.checkpoints import (
    CheckpointError,
    list_checkpoints,
    load_checkpoint,
    resolve_checkpoint,
    save_checkpoint,
)

TASK = TaskConfig(episode_steps=77)


def _save(run_dir, step, seed):
    params, infer, factory = make_brax_policy(seed=seed)
    cfg = ppo_checkpoint.network_config(
        observation_size=5, action_size=3, normalize_observations=True, network_factory=factory
    )
    path = save_checkpoint(
        run_dir / "checkpoints", step, params, cfg, {"task_config": TASK.to_dict(), "seed": seed}
    )
    return path, infer


@pytest.fixture()
def run_dir(tmp_path):
    d = tmp_path / "run"
    d.mkdir()
    return d


def _obs(n=64):
    return np.random.default_rng(2).normal(size=(n, 5)).astype(np.float32)


def test_save_layout_and_load(run_dir):
    path, infer = _save(run_dir, 1000, seed=1)
    assert path.name == "000000001000"
    names = {p.name for p in path.iterdir()}
    assert {"scorpion_meta.json", "ppo_network_config.json"} <= names
    assert not list((run_dir / "checkpoints").glob(".staging-*"))
    ck = load_checkpoint(path)
    assert ck.step == 1000 and ck.meta["task_config"]["episode_steps"] == 77
    assert ck.network_config["network_factory_kwargs"]["activation"] == "tanh"


def test_load_from_relative_path(run_dir, monkeypatch):
    # Orbax wants absolute paths; `train.py --export runs/x` passes a relative one.
    _save(run_dir, 1000, seed=1)
    monkeypatch.chdir(run_dir.parent)
    ck = resolve_checkpoint(run_dir.name)
    assert ck.step == 1000 and ck.params is not None


def test_export_roundtrip_matches_brax(run_dir, tmp_path):
    _save(run_dir, 1000, seed=1)
    _, infer = _save(run_dir, 2000, seed=2)
    pol = export_checkpoint(run_dir, tmp_path / "policy.npz")  # the run dir: newest checkpoint
    assert pol.metadata["training_env_steps"] == 2000
    assert pol.task_config == TASK.to_dict()
    obs = _obs()
    np.testing.assert_allclose(
        Policy.load(tmp_path / "policy.npz")(obs),
        np.asarray(infer(jnp.asarray(obs), jax.random.PRNGKey(0))[0]),
        atol=1e-5,
        rtol=0,
    )


def test_damaged_latest_falls_back_to_previous(run_dir, tmp_path):
    _, infer1 = _save(run_dir, 1000, seed=1)
    p2, _ = _save(run_dir, 2000, seed=2)
    victim = max(
        (p for p in p2.rglob("*") if p.is_file() and p.name != "scorpion_meta.json"),
        key=lambda p: p.stat().st_size,
    )
    data = bytearray(victim.read_bytes())
    data[len(data) // 2] ^= 0xFF
    victim.write_bytes(bytes(data))
    with pytest.warns(
        RuntimeWarning,
        match=r"(?s)skipped damaged checkpoint.*000000002000.*"
        "checksum mismatch",
    ):
        ck = resolve_checkpoint(run_dir)
    assert ck.step == 1000
    with pytest.raises(CheckpointError, match="checksum mismatch"):
        load_checkpoint(p2)
    with pytest.warns(RuntimeWarning):
        pol = export_checkpoint(run_dir, tmp_path / "p.npz")
    obs = _obs()
    np.testing.assert_allclose(
        pol(obs), np.asarray(infer1(jnp.asarray(obs), jax.random.PRNGKey(0))[0]), atol=1e-5
    )


def test_incomplete_checkpoint_and_staging_leftovers(run_dir):
    _save(run_dir, 1000, seed=1)
    p2, _ = _save(run_dir, 2000, seed=2)
    (p2 / "scorpion_meta.json").unlink()  # as if the process died before the meta was written
    (run_dir / "checkpoints" / ".staging-000000003000-1234").mkdir()  # a crashed save
    assert [p.name for p in list_checkpoints(run_dir)] == ["000000001000", "000000002000"]
    with pytest.warns(RuntimeWarning, match="no scorpion_meta.json"):
        assert resolve_checkpoint(run_dir).step == 1000
    _save(run_dir, 3000, seed=3)  # the next save cleans staging leftovers
    assert not list((run_dir / "checkpoints").glob(".staging-*"))


def test_all_damaged_is_a_clear_error(run_dir):
    p1, _ = _save(run_dir, 1000, seed=1)
    (p1 / "ppo_network_config.json").write_text("{}")
    with pytest.raises(
        CheckpointError, match=r"(?s)no usable checkpoint:\n.*000000001000.*checksum"
    ):
        resolve_checkpoint(run_dir)


def test_no_checkpoints_and_missing_dir(tmp_path):
    with pytest.raises(CheckpointError, match="no checkpoints"):
        resolve_checkpoint(tmp_path)
    with pytest.raises(CheckpointError, match="no such run"):
        resolve_checkpoint(tmp_path / "missing")


def test_cli_export(run_dir, tmp_path):
    p1, _ = _save(run_dir, 1000, seed=1)
    out = tmp_path / "cli_policy.npz"
    env = dict(os.environ, NPROC="1")
    res = subprocess.run(
        [sys.executable, "train.py", "--export", str(p1), "--out", str(out)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    assert "wrote" in res.stdout and Policy.load(out).metadata["training_env_steps"] == 1000
    bad = subprocess.run(
        [sys.executable, "train.py", "--export", str(tmp_path / "nothing")],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert bad.returncode == 2 and "no such run or checkpoint" in bad.stderr
    meta = json.loads((p1 / "scorpion_meta.json").read_text())
    assert meta["step"] == 1000 and meta["files"]


def test_cli_export_onnx_and_c(run_dir, tmp_path, capsys):
    """``train.py --export RUN --format onnx|c``: the checkpoint's policy, next to the run."""
    from scorpion_mjx.training.cli import main

    _, infer = _save(run_dir, 2000, seed=2)
    (run_dir / "config.json").write_text(json.dumps({"task": TASK.to_dict()}))
    assert main(["--export", str(run_dir), "--format", "c"]) == 0
    header = (run_dir / "policy.h").read_text()
    assert "2000 training env steps" in header and "scorpion_policy(" in header
    assert "wrote" in capsys.readouterr().out
    assert main(["--format", "c"]) == 2 and "goes with --export" in capsys.readouterr().err
    assert main(["--export", str(run_dir), "--format", "c", "--out", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err
    ort = pytest.importorskip("onnxruntime", reason="the ONNX check needs the [onnx] extra")
    pytest.importorskip("onnx", reason="ONNX export needs the [onnx] extra")
    out = tmp_path / "run.onnx"
    assert main(["--export", str(run_dir), "--format", "onnx", "--out", str(out)]) == 0
    obs = _obs()
    got = ort.InferenceSession(str(out), providers=["CPUExecutionProvider"]).run(
        None, {"observation": obs}
    )[0]
    want, _ = infer(jnp.asarray(obs), jax.random.PRNGKey(0))
    np.testing.assert_allclose(got, np.asarray(want), atol=1e-5)


def test_existing_run_dir_needs_resume(run_dir):
    from scorpion_mjx.training.presets import get_preset
    from scorpion_mjx.training.runner import run_training

    _save(run_dir, 1000, seed=1)
    with pytest.raises(FileExistsError, match="--resume"):
        run_training(get_preset("smoke").replace(env="pointmass"), run_dir=run_dir)


def test_resume_drops_csv_rows_past_the_checkpoint(run_dir):
    from scorpion_mjx.training.progress import CSV_NAME, ProgressLogger, read_csv

    log = ProgressLogger(run_dir, total_steps=300, tensorboard=False, stream=open(os.devnull, "w"))
    for step in (0, 100, 200, 300):
        log(step, {"eval/episode_reward": -1.0, "eval/avg_episode_length": 10.0})
    log.close()
    # The checkpoint at 300 turned out damaged: resuming from 200 must not keep row 300.
    ProgressLogger(run_dir, total_steps=300, step_offset=200, tensorboard=False).close()
    assert [r["env_steps"] for r in read_csv(run_dir / CSV_NAME)] == [0, 100, 200]


def test_without_brax_evals_every_interval_is_timed_and_recorded_on_resume_too(run_dir):
    """Brax with ``run_evals=False`` never calls ``progress_fn(0)``: its first call follows the
    first training interval. That call is an interval like the others (a row with env steps/s),
    and on a resumed run it is new, not the repeat of the checkpoint's row a step-0 eval is."""
    from scorpion_mjx.training.progress import CSV_NAME, ProgressLogger, read_csv

    quiet = io.StringIO()
    log = ProgressLogger(run_dir, total_steps=400, tensorboard=False, stream=quiet)
    log.mark_training_start()  # Brax's initial policy_params_fn
    for step in (100, 200):
        log.mark_epoch_end()
        log(step, {})
    log.close()
    resumed = ProgressLogger(
        run_dir, total_steps=400, step_offset=200, tensorboard=False, stream=quiet
    )
    resumed.mark_training_start()
    for step in (100, 200):
        resumed.mark_epoch_end()
        resumed(step, {})
    resumed.close()
    rows = read_csv(run_dir / CSV_NAME)
    assert [r["env_steps"] for r in rows] == [100, 200, 300, 400]
    assert all(r["env_steps_per_s"] is not None and r["env_steps_per_s"] > 0 for r in rows)
    assert log.intervals == resumed.intervals == 2 and resumed.first_call_s is not None


def test_a_step_0_eval_of_a_resumed_run_is_printed_not_recorded_again(run_dir):
    """With Brax's evals on, a resumed run's step-0 eval repeats the checkpoint's row: kept once."""
    from scorpion_mjx.training.progress import CSV_NAME, ProgressLogger, read_csv

    quiet = io.StringIO()
    log = ProgressLogger(run_dir, total_steps=200, tensorboard=False, stream=quiet)
    for step in (0, 100):
        log(step, {"eval/episode_reward": -1.0})
    log.close()
    resumed = ProgressLogger(
        run_dir, total_steps=200, step_offset=100, tensorboard=False, stream=quiet
    )
    resumed(0, {"eval/episode_reward": -1.0})  # repeats the checkpoint at 100
    resumed.mark_training_start()  # no effect after a step-0 eval
    resumed.mark_epoch_end()
    resumed(100, {"eval/episode_reward": -0.5})
    resumed.close()
    assert [r["env_steps"] for r in read_csv(run_dir / CSV_NAME)] == [0, 100, 200]
    assert resumed.intervals == 1
