"""Physics stays valid over the scenario range: no bad-QACC warning, no NaN, every loop closure
under 1 mm, at the task's 3.5 rad/s and the motors' rated 5 rad/s (docs/physics_validity.md).

C MuJoCo (cheap, seconds): a friction x command sweep, each scenario at the edge of its range
under random actions, and a seeded domain-randomization run; plus the mechanism of the low-
friction fix. MJX: a small randomized batch (slow: one JAX compile).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from scorpion_mjx import scenarios as sc
from scorpion_mjx.bench import report
from scorpion_mjx.bench import validity as V
from scorpion_mjx.paths import scene_path

pytestmark = pytest.mark.skipif(not scene_path().exists(), reason="needs the scorpion scene")

RATED, TASK = 5.0, 3.5
COMMANDS = {
    "turn_left": (-1.0, 1.0),
    "turn_right": (1.0, -1.0),
    "forward": (1.0, 1.0),
    "backward": (-1.0, -1.0),
}


def _model(scenario) -> mujoco.MjModel:
    return sc.load_mj_model(scene_path(), scenario)


def _fixed(m: mujoco.MjModel, motors: tuple[float, float], speed: float):
    lay = V.Layout(m, V.task.TaskConfig())
    ctrl = lay.controls(np.array([[motors[0], motors[1], 0.0]]), speed)[0]
    return lambda k: ctrl


def _random(m: mujoco.MjModel, speed: float, seed: int):
    lay = V.Layout(m, V.task.TaskConfig())
    acts = np.random.default_rng(seed).uniform(-1.0, 1.0, size=(100, 3))
    return lambda k: lay.controls(acts[k : k + 1], speed)[0]


def _assert_valid(out: dict, what: str) -> None:
    assert out["warnings"] == 0 and out["finite"], f"{what}: {out}"
    assert out["max_loop_gap_mm"] < 1.0, f"{what}: {out}"


@pytest.mark.parametrize("mu", [0.2, 0.3, 0.5, 1.0, 1.5])
def test_friction_by_command_sweep(mu):
    """Turning in place at mu 0.3 blew up after 0.07 s before the fix; every command now runs
    2 s clean at both speeds."""
    m = _model(sc.Friction(mu=mu))
    for name, motors in COMMANDS.items():
        for speed in (TASK, RATED):
            out = V.run_condition(m.__copy__(), _fixed(m, motors, speed), seconds=2.0)
            _assert_valid(out, f"mu={mu} {name} at {speed} rad/s")


EDGES = {
    "slope_up_15_low_friction": sc.Slope(degrees=15.0, frame="world", azimuth_deg=0.0)
    + sc.Friction(mu=0.5),
    "slope_down_15": sc.Slope(degrees=15.0, direction="down", frame="world", azimuth_deg=90.0),
    "slope_across_15": sc.Slope(degrees=15.0, direction="across", frame="world"),
    "payload_0.5kg_forward": sc.Payload(mass_kg=0.5, pos_m=(0.08, 0.0, 0.03)),
    "lost_feet": sc.LostFoot(legs=("left_leg1", "right_leg2")),
    "weak_motor": sc.WeakMotor(side="left", factor=0.3),
    "leg_tolerance": sc.LegTolerance(mm=0.3, seed=5),
    "rough_3cm": sc.Rough(height_cm=3.0, seed=2),
    "steps_3cm": sc.StepField(height_cm=3.0, seed=2),
    "everything_low_friction": sc.Friction(mu=0.2)
    + sc.Slope(degrees=10.0, frame="world", azimuth_deg=45.0)
    + sc.Payload(mass_kg=0.4)
    + sc.LostFoot(legs=("left_leg3",))
    + sc.WeakMotor(side="right", factor=0.6),
}


@pytest.mark.parametrize("name", list(EDGES))
def test_scenario_edges_under_random_actions(name):
    m = _model(EDGES[name])
    for seed, speed in ((0, RATED), (1, TASK)):
        out = V.run_condition(
            m.__copy__(),
            _random(m, speed, seed),
            seconds=3.0,
            start_xy_yaw=(0.3 + 0.2 * seed, 0.6, 0.2 + 0.5 * seed),
        )
        _assert_valid(out, f"{name}, seed {seed}, {speed} rad/s")


#: (num_envs, env_steps, episode_steps, terrain, seed) of the seeded randomized C MuJoCo runs.
#: The rough-ground runs are the heavy corner of the randomization: random saturated actions,
#: 6,400 env steps (96,000 physics steps, ~12 s) each. With 4 Newton / 4 line-search iterations
#: and the loop solimp 0.95-0.99 (a24d7b9) seed 11 opened a loop by 6.5 mm in 6 env steps (an
#: unconverged solve: the same episodes re-run with 50 / 50 iterations stay under 0.9 mm); with
#: 5 / 5 and 0.95-0.99, seed 21 had 2 steps of 1.1 mm. The committed 6 / 6 with 0.99-0.995
#: keeps both under 0.6 mm (docs/physics_validity.md).
RANDOMIZED_RUNS = {
    "flat": (6, 240, 40, "none", 11),
    "rough_seed11": (8, 6400, 50, "rough", 11),
    "rough_seed21": (8, 6400, 50, "rough", 21),
}


@pytest.mark.timeout(300)
@pytest.mark.parametrize("run", list(RANDOMIZED_RUNS))
def test_randomized_worlds_in_c_mujoco(run):
    num_envs, env_steps, episode_steps, terrain, seed = RANDOMIZED_RUNS[run]
    rec = V.run_mujoco(
        scene_path(),
        num_envs=num_envs,
        env_steps=env_steps,
        episode_steps=episode_steps,
        motor_speed=RATED,
        terrain=terrain,
        seed=seed,
    )
    assert rec["env_steps"] == env_steps
    assert rec["nan_count"] == 0 and rec["warning_count"] == 0, rec["failures"]
    assert rec["gap_steps_over_limit"] == 0 and rec["max_loop_gap_mm"] < 1.0, rec["failures"]


def test_friction_keeps_the_pyramid_regularization_of_mu_1():
    """The root cause of the low-friction blow-up: MuJoCo regularizes pyramidal friction edges
    with R ~ mu^2 (1 + mu^2) / impratio, 20x stiffer at mu = 0.3 than at 1. Friction(mu)
    rescales impratio so R is the same at any mu <= 1 (and the friction limit is mu)."""
    nominal = mujoco.MjModel.from_xml_path(str(scene_path()))
    assert nominal.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL
    d = mujoco.MjData(nominal)
    mujoco.mj_resetDataKeyframe(nominal, d, 0)
    for _ in range(20):
        mujoco.mj_step(nominal, d)
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    state = np.empty(mujoco.mj_stateSize(nominal, spec))
    mujoco.mj_getState(nominal, d, state, spec)

    def pyramid_r(m):
        dd = mujoco.MjData(m)
        mujoco.mj_setState(m, dd, state, spec)
        mujoco.mj_forward(m, dd)
        rows = dd.efc_type[: dd.nefc] == mujoco.mjtConstraint.mjCNSTR_CONTACT_PYRAMIDAL
        assert rows.any()
        return dd.efc_R[: dd.nefc][rows]

    raw = nominal.__copy__()
    raw.geom_friction[:, 0] = 0.3  # lowered by hand: stiff rows
    r1, r_raw, r_fixed = pyramid_r(nominal), pyramid_r(raw), pyramid_r(_model(sc.Friction(0.3)))
    np.testing.assert_allclose(r_raw / r1, 0.3**2 * (1 + 0.3**2) / 2, rtol=1e-6)
    np.testing.assert_allclose(r_fixed, r1, rtol=1e-9)
    assert _model(sc.Friction(1.5)).opt.impratio == nominal.opt.impratio


def test_validity_cli_writes_a_benchmark_record(tmp_path):
    out = tmp_path / "v.json"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "scorpion_mjx.bench.validity",
            "--engine",
            "mujoco",
            "--num-envs",
            "2",
            "--env-steps",
            "20",
            "--episode-steps",
            "10",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode in (0, 1), proc.stderr
    (rec,) = json.loads(out.read_text())
    assert proc.returncode == (0 if rec["valid"] else 1)
    assert report.validate_record(rec) == []
    for key in ("nan_count", "warning_count", "gap_steps_over_limit", "max_loop_gap_mm"):
        assert key in rec
    assert rec["engine"] == "validity-mujoco" and rec["env_steps"] == 20
    bad = subprocess.run(
        [sys.executable, "-m", "scorpion_mjx.bench.validity", "--num-envs", "0"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert bad.returncode == 2 and "--num-envs must be >= 1" in bad.stderr


@pytest.mark.slow
def test_randomized_worlds_in_mjx(monkeypatch):
    """No NaN, no bad acceleration, every loop under 1 mm; the record names the world of each
    gap event (counted here from 0.05 mm, so that there are some to name); and a SIGTERM (what
    ``timeout`` sends) in the stepping loop ends the run with its record, marked incomplete."""
    pytest.importorskip("jax")
    monkeypatch.setattr(V, "GAP_LIMIT_M", 5e-5)
    monkeypatch.setattr(V, "PROGRESS_EVERY_S", 0.0)  # a progress line after every control step
    lines = []

    def log_and_cut(text: str) -> None:
        lines.append(text)
        if " env steps, " in text and text.strip().startswith("120 "):
            os.kill(os.getpid(), signal.SIGTERM)  # after 30 control steps of 4 envs

    monkeypatch.setattr(V, "log", log_and_cut)
    before = signal.getsignal(signal.SIGTERM)
    rec = V.run_mjx(
        scene_path(),
        num_envs=4,
        env_steps=4 * 1000,
        episode_steps=30,
        motor_speed=RATED,
        terrain="none",
        seed=2,
    )
    assert rec["stopped_by"] == "SIGTERM" and rec["complete"] is False
    assert rec["env_steps"] == 4 * 30 and rec["env_steps_requested"] == 4000
    assert any("SIGTERM: stopped at 120 of 4,000 env steps" in t for t in lines)
    assert signal.getsignal(signal.SIGTERM) is before  # the loop's handler is gone again
    assert rec["nan_count"] == 0 and rec["warning_count"] == 0
    assert rec["max_loop_gap_mm"] < 1.0
    assert rec["gap_steps_over_limit"] > 0 and len(rec["failures"]) == min(
        20, rec["gap_steps_over_limit"]
    )
    event = rec["failures"][0]
    assert event["what"] == "gap" and event["gap_mm"] >= 0.05 and 0 <= event["env"] < 4
    assert any(label.startswith("friction(") for label in event["scenario"])
    # where the robot was: upright at the home pose's height on the flat floor (no flip
    # from 30 steps of random actions), and no overflow flags outside MuJoCo Warp
    assert 0.03 < event["base_z_m"] < 0.2 and event["base_up_z"] > 0.5
    assert "overflow" not in event
