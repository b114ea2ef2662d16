"""Multi-host training through ``jax.distributed``: two processes on this machine (one CPU
device each, gloo collectives) train one run together; process 0 alone logs and checkpoints,
and the checkpoint restores in a plain single-process export."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from scorpion_mjx.training.distributed import ClusterSpec

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.timeout(900)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_two_processes_train_one_run(tmp_path):
    run_dir = tmp_path / "run"
    port = _free_port()
    env = {**os.environ, "NPROC": "1", "PYTHONUNBUFFERED": "1"}
    env.pop("XLA_FLAGS", None)  # one device per process
    args = [
        sys.executable, str(ROOT / "train.py"), "--preset", "smoke", "--env", "pointmass",
        "--num-envs", "8", "--batch-size", "8", "--num-minibatches", "2",
        "--unroll-length", "10", "--num-timesteps", "3200", "--num-evals", "3",
        "--num-eval-envs", "4", "--coordinator-address", f"127.0.0.1:{port}",
        "--num-processes", "2", "--run-dir", str(run_dir),
    ]  # fmt: skip
    logs = [open(tmp_path / f"p{i}.log", "w+") for i in range(2)]  # noqa: SIM115
    procs = [
        subprocess.Popen(
            [*args, "--process-id", str(i)], env=env, stdout=logs[i], stderr=subprocess.STDOUT
        )
        for i in range(2)
    ]
    try:
        rcs = [p.wait(timeout=800) for p in procs]
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
    out = [(tmp_path / f"p{i}.log").read_text() for i in range(2)]
    assert rcs == [0, 0], f"process logs:\n--- 0 ---\n{out[0][-3000:]}\n--- 1 ---\n{out[1][-3000:]}"
    assert "'processes': 2" in out[0] and "'process_id': 1" in out[1]
    # Brax spans both processes: 2 global devices, each stepping num_envs / 2 envs.
    assert "'global_devices': 2" in out[0]
    # Process 0 wrote the run (log lines, checkpoints, policy); process 1 wrote nothing there.
    assert "[eval 3/3]" in out[0] and "[eval" not in out[1]
    ckpts = sorted(p.name for p in (run_dir / "checkpoints").iterdir() if p.name.isdigit())
    assert len(ckpts) == 2, ckpts
    assert (run_dir / "policy.npz").is_file()
    # The multi-process checkpoint restores in a single process.
    exp = subprocess.run(
        [sys.executable, str(ROOT / "train.py"), "--export", str(run_dir), "--out",
         str(tmp_path / "p.npz")],
        capture_output=True, text=True, timeout=300, env=env,
    )  # fmt: skip
    assert exp.returncode == 0, exp.stderr[-2000:]


def test_cluster_flags_are_checked_before_jax_starts():
    ok = ClusterSpec("host:1234", 2, 1)
    ok.validate()
    assert ok.enabled and not ClusterSpec().enabled
    bad = [
        (ClusterSpec("host:1234", 2, None), "all three"),
        (ClusterSpec("host", 2, 0), "HOST:PORT"),
        (ClusterSpec("host:1", 2, 2), r"\[0, 2\)"),
        (ClusterSpec("host:1", 0, 0), ">= 1"),
        (ClusterSpec("host:1", 2, 0, auto=True), "do not combine"),
    ]
    for spec, msg in bad:
        with pytest.raises(ValueError, match=msg):
            spec.validate()
    cli = subprocess.run(
        [sys.executable, str(ROOT / "train.py"), "--coordinator-address", "h:1",
         "--num-processes", "2"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert cli.returncode == 2 and "all three" in cli.stderr
