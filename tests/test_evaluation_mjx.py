"""MJX engine vs the C MuJoCo replay (sim-to-sim), and the MJX engine through the CLI.

Tolerance (stated): replaying the same smooth action sequence from the same two starts for
100 control steps (10 s), MJX (float32, JAX impl) and C MuJoCo (float64) keep the base within
1 cm over the first 10 steps and within 20 % of the distance walked over all 100, and the yaw
within 0.25 rad. Contact-rich walking is chaotic and MJX-JAX lacks the J̇·v term of connect
constraints, so the runs drift apart slowly; a wrong substep count, action scaling, sign,
held claw or start pose gives errors of the order of the distance walked.
Measured on the real scene (commit 57ec35a, seed 0, H100 host and this CPU alike): max 1.5 /
0.9 cm position (0.2 / 0.15 cm after 10 steps) and 0.024 / 0.035 rad yaw, ~31 cm walked. (The
previous robot revision walked 75-80 cm with the same actions and drifted 2.3 / 8.8 cm,
0.19 / 0.23 rad.)
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from scorpion_mjx import task
from scorpion_mjx.evaluation import protocols
from scorpion_mjx.evaluation.runner import default_policy_path
from scorpion_mjx.paths import scene_path

pytest.importorskip("mujoco.mjx")
pytest.importorskip("jax")

REPO = Path(__file__).resolve().parents[1]
STANDIN = Path(__file__).parent / "assets" / "standin_scene.xml"
SHIPPED_POLICY = default_policy_path()
STEPS = 100


class OpenLoop:
    """The same action sequence for every run: a[k % T] (batched calls get it tiled)."""

    def __init__(self, actions: np.ndarray) -> None:
        self.actions, self.k = actions, 0

    def __call__(self, obs):
        a = self.actions[self.k % len(self.actions)]
        self.k += 1
        return np.tile(a, (obs.shape[0], 1)) if np.ndim(obs) == 2 else a


def smooth_actions(steps: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    acts, x = np.zeros((steps, 3)), np.zeros(3)
    for k in range(steps):
        x = 0.9 * x + 0.3 * rng.normal(size=3)
        acts[k] = x
    acts[:, :2] += 0.4
    return np.clip(acts, -1.0, 1.0)


@pytest.fixture(scope="module")
def both_engines():
    if not scene_path().exists():
        pytest.skip("the sim-to-sim tolerance is calibrated on the real scene, which is absent")
    cfg = task.TaskConfig()
    acts = smooth_actions(STEPS)
    out = {}
    for engine in ("mujoco", "mjx"):
        res, roll = protocols.random_starts(
            engine,
            scene_path(),
            cfg,
            OpenLoop(acts),
            runs=2,
            steps=STEPS,
            seed=0,
            progress=False,
            workers=1,
        )
        out[engine] = (res, roll)
    return out


@pytest.mark.slow
@pytest.mark.timeout(1200)
def test_same_starts_in_both_engines(both_engines):
    (a, ra), (b, rb) = both_engines["mujoco"], both_engines["mjx"]
    for ka in ("start_x_cm", "start_y_cm", "start_yaw_rad"):
        assert [r[ka] for r in a["per_run"]] == [r[ka] for r in b["per_run"]]
    np.testing.assert_allclose(ra.xy_cm[:, 0], rb.xy_cm[:, 0], atol=1e-4)
    assert set(a) == set(b)
    assert rb.timing["compile_s"] > 0


@pytest.mark.slow
@pytest.mark.timeout(1200)
def test_sim_to_sim_within_tolerance(both_engines):
    ra, rb = both_engines["mujoco"][1], both_engines["mjx"][1]
    assert not any(ra.terminated_step) and not any(rb.terminated_step)
    dxy = np.linalg.norm(ra.xy_cm - rb.xy_cm, axis=-1)  # (runs, steps + 1)
    dyaw = np.abs(np.angle(np.exp(1j * (ra.yaw - rb.yaw))))
    walked = np.linalg.norm(np.diff(ra.xy_cm, axis=1), axis=-1).sum(axis=1)
    assert np.all(walked > 15.0), walked  # the sequence really walks
    assert np.all(dxy[:, :11].max(axis=1) < 1.0), dxy[:, :11].max(axis=1)
    assert np.all(dxy.max(axis=1) < 0.2 * walked), (dxy.max(axis=1), walked)
    assert np.all(dyaw.max(axis=1) < 0.25), dyaw.max(axis=1)


@pytest.mark.slow
@pytest.mark.timeout(900)
def test_cli_mjx_engine_on_the_standin(tmp_path):
    p = subprocess.run(
        [
            sys.executable,
            str(REPO / "evaluate.py"),
            "--controller",
            "heading",
            "--engine",
            "mjx",
            "--model",
            str(STANDIN),
            "--runs",
            "3",
            "--steps",
            "30",
            "--out",
            str(tmp_path),
            "--quiet",
            "--protocol",
            "all",
            "--shift-phase-s",
            "2",
        ],
        capture_output=True,
        text=True,
        timeout=900,
        cwd=REPO,
    )
    assert p.returncode == 0, p.stderr[-3000:]
    rep = json.loads((tmp_path / "report.json").read_text())
    assert rep["engine"] == "mjx" and rep["runs"] == 3
    assert rep["protocols"]["waypoint-shift"]["steps"] == 40
    assert rep["protocols"]["random-starts"]["timing"]["compile_s"] > 0


@pytest.mark.slow
@pytest.mark.timeout(3600)
def test_shipped_policy_agrees_between_engines(tmp_path):
    """Converged counts within 1 of 25 and mean final errors within 2 cm, C vs MJX.

    The C MuJoCo side is the shipped record's first check seed, which
    ``tests/test_shipped_policy.py`` re-measures in C MuJoCo on every CI run (within one run
    and 1 cm of the record); evaluating it again here would repeat that work.
    """
    if not SHIPPED_POLICY.exists():
        pytest.skip(f"no shipped policy at {SHIPPED_POLICY} yet")
    from scorpion_mjx.evaluation import run_evaluation

    record = json.loads(SHIPPED_POLICY.with_suffix(".json").read_text())
    seed, c_side = next(iter(record["check"].items()))
    b = run_evaluation(policy_path=SHIPPED_POLICY, engine="mjx", seed=int(seed), progress=False)
    assert b["runs"] == c_side["runs"] == 25
    assert abs(c_side["converged"] - b["converged"]) <= 1, (c_side["converged"], b["converged"])
    assert abs(c_side["mean_final_error_cm"] - b["mean_final_error_cm"]) < 2.0
