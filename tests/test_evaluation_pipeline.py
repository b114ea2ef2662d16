"""run_evaluation end to end on the C MuJoCo replay: heading baseline and a random policy."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from scorpion_mjx import task
from scorpion_mjx.evaluation import HeadingController, run_evaluation
from scorpion_mjx.paths import scene_path

STANDIN = Path(__file__).parent / "assets" / "standin_scene.xml"
REAL = scene_path().exists()


@pytest.fixture(scope="module")
def model_path() -> Path:
    return scene_path() if REAL else STANDIN


def random_policy_file(path: Path, seed: int = 0, observation: str = "paper") -> Path:
    """A policy.npz in the exact export format, with random weights (scorpion_mjx.policy)."""
    from scorpion_mjx.policy import Policy

    cfg = task.TaskConfig(observation=observation)
    rng = np.random.default_rng(seed)
    sizes = [cfg.observation_size, 128, 64, 2 * cfg.action_size]
    kernels = [
        rng.normal(0, 1 / np.sqrt(a), (a, b)) for a, b in zip(sizes[:-1], sizes[1:], strict=True)
    ]
    biases = [rng.normal(0, 0.1, b) for b in sizes[1:]]
    p = Policy(
        kernels=kernels,
        biases=biases,
        obs_mean=np.zeros(cfg.observation_size),
        obs_std=np.ones(cfg.observation_size),
        metadata={
            "activation": "tanh",
            "hidden_sizes": [128, 64],
            "observation_size": cfg.observation_size,
            "action_size": cfg.action_size,
            "task_config": cfg.to_dict(),
        },
    )
    p.save(path)
    return path


def test_heading_controller_batches_like_a_single_call():
    c = HeadingController()
    obs = np.random.default_rng(0).uniform(-1, 1, (7, 5))
    batch = c(obs)
    assert batch.shape == (7, 3) and np.all(np.abs(batch) <= 1)
    np.testing.assert_allclose(batch, np.stack([c(o) for o in obs]))


def test_heading_controller_turns_toward_and_stops_at_the_target():
    c = HeadingController()
    # target straight ahead (base at x=-0.5 m, facing +x): walk forward, no steering
    a = c(np.array([-0.5, 0.0, 0.0, 0.0, 0.0]))
    assert a[0] > 0.5 and a[1] == pytest.approx(a[0])
    # target to the left (base south of the target, facing +x): turn left = right forward
    a = c(np.array([0.0, -0.5, 0.0, 0.0, 0.0]))
    assert a[1] > 0 > a[0]
    # at the target: stop
    np.testing.assert_allclose(c(np.array([0.001, 0.0, 0.0, 0.0, 1.0]))[:2], 0.0)


def test_heading_controller_acts_the_same_on_every_observation_kind():
    """The controller reads the waypoint from any observation; the same poses give the same
    actions whichever observation the task config names."""
    rng = np.random.default_rng(4)
    pos = np.concatenate([rng.uniform(-1, 1, (16, 2)), np.full((16, 1), 0.05)], axis=1)
    quat = task.yaw_to_quat(rng.uniform(-np.pi, np.pi, 16), np)
    target = rng.uniform(-50, 50, (16, 2))
    actions = {}
    for kind in task.OBSERVATION_KINDS:
        cfg = task.TaskConfig(observation=kind)
        cranks = rng.uniform(-3.5, 3.5, (16, 2))  # read by the cranks kind, ignored by the rest
        obs = task.observation(pos, quat, target, cfg, np, crank_speed=cranks)
        actions[kind] = HeadingController(cfg)(obs)
    for kind, a in actions.items():
        np.testing.assert_allclose(a, actions["paper"], atol=1e-9, err_msg=kind)


def test_heading_baseline_random_starts(model_path, tmp_path):
    rep = run_evaluation(
        controller_kind="heading",
        model_path=model_path,
        runs=3,
        steps=1000,
        seed=0,
        out_dir=tmp_path,
        progress=False,
    )
    on_disk = json.loads((tmp_path / "report.json").read_text())
    for key in (
        "runs",
        "converged",
        "failure_rate",
        "mean_final_error_cm",
        "seed",
        "engine",
        "margin_cm",
        "per_run",
        "wall_time_s",
        "controller",
        "task_config",
    ):
        assert key in on_disk, key
    assert on_disk["runs"] == 3 and len(on_disk["per_run"]) == 3
    assert on_disk["engine"] == "mujoco" and on_disk["margin_cm"] == 5.0
    for name in on_disk["plots"]:
        assert (tmp_path / name).stat().st_size > 1000
    assert {
        "random_starts_trajectories.png",
        "random_starts_distance.png",
        "random_starts_xy.png",
    } <= set(on_disk["plots"])
    if not REAL:  # the wheeled stand-in: the baseline must converge every time
        assert rep["converged"] == 3 and rep["mean_final_error_cm"] < 5.0
    else:
        assert rep["mean_final_error_cm"] < np.mean([r["initial_error_cm"] for r in rep["per_run"]])


def test_waypoint_shift_with_a_random_policy(model_path, tmp_path):
    pol = random_policy_file(tmp_path / "rand.npz")
    rep = run_evaluation(
        policy_path=pol,
        model_path=model_path,
        protocol="waypoint-shift",
        shift_phase_s=5.0,
        out_dir=tmp_path / "out",
        progress=False,
    )
    ws = rep["protocols"]["waypoint-shift"]
    assert ws["steps"] == 100 and [p["target_cm"] for p in ws["phases"]] == [[-50, -50], [0, 0]]
    assert rep["controller"] == "policy" and rep["policy_metadata"]["hidden_sizes"] == [128, 64]
    assert {"waypoint_shift_xy.png", "waypoint_shift_path.png"} <= set(rep["plots"])
    assert (tmp_path / "out" / "report.json").exists()


def test_policy_with_another_observation_runs_in_its_own_task(model_path, tmp_path):
    pol = random_policy_file(tmp_path / "sincos.npz", observation="sincos_yaw")
    rep = run_evaluation(
        policy_path=pol,
        model_path=model_path,
        runs=2,
        steps=20,
        progress=False,
        compare_baseline=True,
    )
    assert rep["task_config"]["observation"] == "sincos_yaw"
    assert rep["baseline"]["controller"] == "heading" and rep["baseline"]["runs"] == 2


def test_worker_processes_give_the_same_result(model_path):
    from scorpion_mjx.evaluation import protocols

    cfg = task.TaskConfig()
    ctl = HeadingController(cfg)
    kw = dict(runs=3, steps=150, seed=4, progress=False)
    one, r1 = protocols.random_starts("mujoco", model_path, cfg, ctl, workers=1, **kw)
    two, r2 = protocols.random_starts("mujoco", model_path, cfg, ctl, workers=2, **kw)
    assert r2.timing["workers"] == 2
    np.testing.assert_array_equal(r1.xy_cm, r2.xy_cm)
    np.testing.assert_array_equal(r1.dist_cm, r2.dist_cm)
    assert one["per_run"] == two["per_run"]
