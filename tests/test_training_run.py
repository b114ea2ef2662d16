"""End-to-end training runs through ``train.py``: learning, crash + resume, several devices.

The runs use the tiny ``pointmass`` env (same observation/action sizes and metrics as the
scorpion env, learnable in seconds), so they test the training stack, not the robot. They run
as subprocesses, like a user would, sharing a JAX persistent compilation cache so the resumed
run does not compile again. The scorpion ``smoke`` run is marked slow.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from scorpion_mjx.policy import Policy
from scorpion_mjx.training.progress import read_csv

ROOT = Path(__file__).resolve().parent.parent
POINTMASS = [
    "--preset",
    "smoke",
    "--env",
    "pointmass",
    "--task",
    "episode_steps=50",
    "--num-envs",
    "16",
    "--batch-size",
    "16",
    "--num-minibatches",
    "4",
    "--unroll-length",
    "10",
    "--num-timesteps",
    "102400",
    "--num-evals",
    "6",
    "--num-eval-envs",
    "32",
    "--seed",
    "0",
    "--progress-every-s",  # lines between evals (CPU), often enough to see in a short run
    "0.1",
]
TOTAL = 102_400
PER_EVAL = 20_480


def _env(cache_dir, **extra):
    env = dict(
        os.environ,
        NPROC="1",
        JAX_COMPILATION_CACHE_DIR=str(cache_dir),
        JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS="0",
        JAX_PERSISTENT_CACHE_MIN_ENTRY_SIZE_BYTES="0",
        PYTHONUNBUFFERED="1",
    )
    env.update(extra)
    return env


@pytest.fixture(scope="module")
def crashed_then_resumed(tmp_path_factory):
    """Train, kill -9 the process after its 3rd eval (40,960 steps), then --resume it."""
    tmp = tmp_path_factory.mktemp("train")
    cache, run_dir = tmp / "jax_cache", tmp / "run"
    env = _env(cache)
    t0 = time.monotonic()
    # a relative run dir from another working directory (Orbax needs absolute paths inside)
    proc = subprocess.Popen(
        [sys.executable, str(Path(ROOT) / "train.py"), *POINTMASS, "--run-dir", "run"],
        cwd=tmp,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    first_log = []
    try:
        for line in proc.stdout:
            first_log.append(line)
            if line.startswith("[eval 3/6]"):
                proc.send_signal(signal.SIGKILL)
                break
            if time.monotonic() - t0 > 400:
                break
    finally:
        proc.kill()
        proc.wait(timeout=60)
    first_log = "".join(first_log)
    assert "[eval 3/6]" in first_log, first_log
    assert not (run_dir / "policy.npz").exists(), "the run should have been killed mid-way"
    t1 = time.monotonic()
    res = subprocess.run(
        [sys.executable, str(Path(ROOT) / "train.py"), "--resume", "run"],
        cwd=tmp,
        env=env,
        capture_output=True,
        text=True,
        timeout=400,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    return {
        "run_dir": run_dir,
        "first_log": first_log,
        "resume_log": res.stdout,
        "first_s": t1 - t0,
        "resume_s": time.monotonic() - t1,
    }


def test_config_json(crashed_then_resumed):
    run_dir = crashed_then_resumed["run_dir"]
    rec = json.loads((run_dir / "config.json").read_text())
    assert rec["train"]["env"] == "pointmass" and rec["train"]["num_envs"] == 16
    assert rec["task"]["episode_steps"] == 50
    assert rec["layout"]["env_steps_per_eval"] == PER_EVAL
    assert rec["layout"]["total_env_steps"] == TOTAL
    assert rec["devices"]["platform"] == "cpu" and rec["devices"]["used"] == 1
    assert set(rec["versions"]) >= {"brax", "jax", "mujoco", "scorpion_mjx"}
    assert rec["resumed_from_step"] >= 2 * PER_EVAL


def test_resume_continues_step_count(crashed_then_resumed):
    run_dir, log = crashed_then_resumed["run_dir"], crashed_then_resumed["resume_log"]
    line = next(ln for ln in log.splitlines() if ln.startswith("resuming"))
    start = int(line.split("(")[1].split(" env steps")[0].replace(",", ""))
    assert start in (2 * PER_EVAL, 3 * PER_EVAL)  # the kill may land after the next save
    rows = read_csv(run_dir / "progress.csv")
    steps = [int(r["env_steps"]) for r in rows]
    assert steps == sorted(set(steps)), steps  # no restart from 0, no duplicates
    assert steps[0] == 0 and steps[-1] == TOTAL
    assert "[eval 2/" in log and f"step {start + PER_EVAL:,}/{TOTAL:,}" in log
    ckpts = sorted(p.name for p in (run_dir / "checkpoints").iterdir())
    assert ckpts[-1] == f"{TOTAL:012d}" and f"{start:012d}" in ckpts


def test_learns_and_exports(crashed_then_resumed):
    run_dir = crashed_then_resumed["run_dir"]
    rows = read_csv(run_dir / "progress.csv")
    first, last = rows[0], rows[-1]
    assert first["final_distance_cm"] > 80  # the untrained policy does not reach the target
    assert last["final_distance_cm"] < 20, rows
    assert last["mean_distance_cm"] < 0.5 * first["mean_distance_cm"]
    assert last["eval_return"] > first["eval_return"]
    pol = Policy.load(run_dir / "policy.npz")
    assert pol.metadata["training_env_steps"] == TOTAL
    assert pol.metadata["task_config"]["episode_steps"] == 50
    assert pol.hidden_sizes == (128, 64)
    assert (run_dir / "learning_curve.png").stat().st_size > 1000
    assert any((run_dir / "tensorboard").iterdir())
    timings = json.loads((run_dir / "timings.json").read_text())
    assert timings["train_s"] > 0 and timings["compile_s"] >= 0


def test_progress_lines(crashed_then_resumed):
    log = crashed_then_resumed["first_log"]
    assert "setup+compile+first eval" in log
    line = next(ln for ln in log.splitlines() if ln.startswith("[eval 2/6]"))
    for part in ("env steps/s", "return", "distance final", "cm, mean", "ETA"):
        assert part in line, line
    # between evals: lines from the training env's host callback, none during the first eval
    lines = log.splitlines()
    first_eval = next(i for i, ln in enumerate(lines) if ln.startswith("[eval 1/6]"))
    live = [(i, ln) for i, ln in enumerate(lines) if ln.startswith("  training: step ")]
    assert live and live[0][0] > first_eval, log
    steps = [int(ln.split()[2].split("/")[0].replace(",", "")) for _, ln in live]
    assert all(0 < s <= 2 * PER_EVAL for s in steps), steps  # the log stops at eval 3
    assert steps == sorted(steps), steps
    for _, ln in live:
        assert "env steps/s | next eval in " in ln and "| ETA " in ln, ln
    print(
        f"\nfirst run (to kill) {crashed_then_resumed['first_s']:.1f}s, "
        f"resume {crashed_then_resumed['resume_s']:.1f}s"
    )


def test_two_local_devices(tmp_path):
    """With 2 (forced CPU) devices Brax pmaps; the layout must divide by 2."""
    env = _env(tmp_path / "cache", XLA_FLAGS="--xla_force_host_platform_device_count=2")
    args = [
        "--preset",
        "smoke",
        "--env",
        "pointmass",
        "--task",
        "episode_steps=20",
        "--num-envs",
        "8",
        "--batch-size",
        "8",
        "--num-minibatches",
        "2",
        "--unroll-length",
        "5",
        "--num-timesteps",
        "160",
        "--num-evals",
        "2",
        "--num-eval-envs",
        "4",
        "--run-dir",
        str(tmp_path / "run"),
    ]
    res = subprocess.run(
        [sys.executable, "train.py", *args],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=400,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    assert "devices: 2 x cpu" in res.stdout
    rec = json.loads((tmp_path / "run" / "config.json").read_text())
    assert rec["devices"]["used"] == 2
    assert Policy.load(tmp_path / "run" / "policy.npz").metadata["training_env_steps"] == 160
    bad = subprocess.run(
        [
            sys.executable,
            "train.py",
            *args[:-2],
            "--num-envs",
            "3",
            "--batch-size",
            "3",
            "--run-dir",
            str(tmp_path / "bad"),
        ],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=400,
    )
    assert bad.returncode != 0 and "divide by the 2 local devices" in bad.stderr + bad.stdout


@pytest.mark.slow
def test_scorpion_smoke_preset_reduces_distance(tmp_path):
    """The ``smoke`` preset on the real model and the C MuJoCo backend: distance falls."""
    pytest.importorskip("scorpion_mjx.envs")
    t0 = time.monotonic()
    res = subprocess.run(
        [
            sys.executable,
            "train.py",
            "--preset",
            "smoke",
            "--no-evaluate",
            "--run-dir",
            str(tmp_path / "run"),
        ],
        cwd=ROOT,
        env=_env(tmp_path / "cache"),
        capture_output=True,
        text=True,
        timeout=900,
    )
    wall = time.monotonic() - t0
    assert res.returncode == 0, res.stdout + res.stderr
    rows = read_csv(tmp_path / "run" / "progress.csv")
    print(f"\nsmoke preset wall time {wall:.1f}s\n" + res.stdout)
    assert rows[-1]["mean_distance_cm"] < rows[0]["mean_distance_cm"], rows
    assert rows[-1]["final_distance_cm"] < rows[0]["final_distance_cm"], rows


def test_wall_budget_ends_the_run_like_a_finished_one(tmp_path):
    """``--max-wall-s`` stops at the first eval after which another interval would not fit,
    keeps that checkpoint, and still exports the policy (a planned end, not a crash). It also
    runs Brax PPO's ``bootstrap_on_timeout``, which needs the wrapper's ``time_out`` flag, and
    its adaptive-KL learning rate (``--desired-kl``), whose optimizer state differs."""
    run_dir = tmp_path / "run"
    res = subprocess.run(
        [sys.executable, str(ROOT / "train.py"), *POINTMASS, "--max-wall-s", "1",
         "--bootstrap-on-timeout", "--desired-kl", "0.01",
         "--run-dir", str(run_dir)],
        env=_env(tmp_path / "jax_cache"), capture_output=True, text=True, timeout=400,
    )  # fmt: skip
    assert res.returncode == 0, res.stdout + res.stderr
    assert f"ending at {PER_EVAL:,} env steps: wall budget" in res.stdout
    assert "[eval 3/6]" not in res.stdout
    ckpts = sorted(p.name for p in (run_dir / "checkpoints").iterdir())
    assert ckpts == [f"{PER_EVAL:012d}"]
    assert Policy.load(run_dir / "policy.npz").metadata["training_env_steps"] == PER_EVAL
    assert json.loads((run_dir / "config.json").read_text())["train"]["desired_kl"] == 0.01


def test_desired_kl_picks_brax_s_adaptive_schedule_and_rejects_bad_values():
    from scorpion_mjx.training.presets import PRESETS, TrainConfig
    from scorpion_mjx.training.runner import lr_schedule_kwargs

    assert lr_schedule_kwargs(None) == {}
    assert lr_schedule_kwargs(0.01) == {"learning_rate_schedule": "ADAPTIVE_KL", "desired_kl": 0.01}
    assert all(p.desired_kl is None for p in PRESETS.values())  # the paper's fixed rate
    for bad in (0.0, -0.01, 1.5):
        with pytest.raises(ValueError, match="desired_kl"):
            TrainConfig(desired_kl=bad).validate()
