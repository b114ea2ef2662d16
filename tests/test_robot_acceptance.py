"""Physics acceptance of the scorpion model (issue: the robot), in C MuJoCo and MJX.

Thresholds are the issue's; the measurements come from scorpion_mjx.robot.acceptance, which
also prints them (``python -m scorpion_mjx.robot.acceptance --mjx``).
"""

from __future__ import annotations

import json
import math
import os

import mujoco
import numpy as np
import pytest
from markers import needs_warp

from scorpion_mjx import paths
from scorpion_mjx.robot import acceptance as A


@pytest.fixture(scope="module")
def sim() -> A.Sim:
    return A.Sim.load(paths.scene_path())


def test_interface_names(sim):
    names = A.measure_names(sim)
    assert names["missing_actuators"] == []
    assert names["base_has_free_joint"] and names["base_qposadr"] == 0


def test_base_frame_points_forward_to_the_claws(sim):
    sim.reset()
    m, d = sim.model, sim.data
    for side in ("left", "right"):
        # geoms, not bodies: the stinger is welded to the tail and fused into it at compile time
        chela = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"chela_{side}_collision")
        stinger = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "stinger_collision")
        assert min(chela, stinger) >= 0
        assert d.geom_xpos[chela][0] > 0.1 > -0.1 > d.geom_xpos[stinger][0]
    base = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "base")
    np.testing.assert_allclose(d.xmat[base].reshape(3, 3), np.eye(3), atol=1e-12)


def test_robot_scale_and_mass(sim):
    m = sim.model
    total = float(np.sum(m.body_mass))
    assert 0.5 <= total <= 1.5
    base = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "base")
    box = [g for g in range(m.ngeom) if m.geom_bodyid[g] == base and m.geom_type[g] == 6]
    length = 2 * max(m.geom_size[g][0] for g in box)
    assert 0.20 <= length <= 0.30
    legs = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b) for b in range(m.nbody)]
    assert sum(1 for n in legs if "_leg" in n) == 8


def test_standing_still_30s(sim):
    out = A.measure_stand(sim, seconds=30.0)
    assert out["finite"] and out["warnings"] == 0
    assert out["drift_cm"] < 1.0
    assert out["max_loop_gap_mm"] < 1.0


@pytest.mark.parametrize("command", [A.MOTOR_SPEED, -A.MOTOR_SPEED])
def test_walks_straight_both_ways(sim, command):
    out = A.measure_walk(sim, command, seconds=30.0)
    assert out["finite"] and out["warnings"] == 0
    assert math.copysign(1.0, command) * out["forward_speed_cm_s"] >= 4.0
    assert abs(out["heading_change_deg"]) < 15.0
    assert out["max_abs_pitch_deg"] < 10.0
    assert out["max_loop_gap_mm"] < 1.0


@pytest.mark.parametrize("tail", [-0.47, 0.26])
def test_walks_level_at_both_tail_limits(sim, tail):
    """The tail shifts the centre of mass; the gait must not rear up at either end."""
    out = A.measure_walk(sim, A.MOTOR_SPEED, seconds=10.0, tail=tail)
    assert out["finite"]
    assert out["max_abs_pitch_deg"] < 10.0
    assert out["forward_speed_cm_s"] >= 4.0


def test_turns_in_place(sim):
    out = A.measure_turn(sim, seconds=10.0)
    assert out["finite"]
    assert abs(out["yaw_rate_rad_s"]) >= 0.2
    # left forward, right backward turns clockwise seen from above
    assert out["yaw_rate_rad_s"] < 0
    assert out["max_loop_gap_mm"] < 1.0


def test_every_crank_follows_its_motor(sim):
    out = A.measure_crank_rates(sim, revolutions=20.0)
    assert out["motor_revolutions"] > 19.0
    assert out["max_rate_error"] < 0.02
    assert not out["any_reversed"], out["min_crank_speed_rad_s"]
    assert out["max_loop_gap_mm"] < 1.0


def test_tail_servo_tracks(sim):
    out = A.measure_tail(sim)
    assert out["max_abs_error_rad"] < 0.02


def test_collision_only_with_the_floor(sim):
    m = sim.model
    floor = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
    colliding = [g for g in range(m.ngeom) if m.geom_contype[g] or m.geom_conaffinity[g]]
    for g in colliding:
        if g == floor:
            continue
        # robot geoms can never collide with each other ...
        assert m.geom_contype[g] == 0
        # ... and only feet, body, stinger and claws may touch the floor (named by geom: the
        # stinger is welded to the tail and fused into it at compile time)
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g)
        assert name in ("base_collision", "stinger_collision") or (
            name.endswith("_collision") and ("_leg" in name or name.startswith("chela_"))
        ), name


@pytest.mark.timeout(900)
def test_loop_gap_in_mjx():
    out = A.measure_mjx_loop_gap(paths.scene_path(), seconds=3.0)
    assert out["mjx_finite"]
    assert out["mjx_max_loop_gap_mm"] < 1.0
    assert out["mjx_walk_dx_cm"] > 12.0  # 3 s at >= 4 cm/s


@pytest.mark.timeout(900)
@needs_warp
def test_loop_gap_on_mujoco_warp():
    """The fast GPU path (MJX's MuJoCo Warp implementation) keeps the acceptance figures too."""
    out = A.measure_mjx_loop_gap(paths.scene_path(), seconds=3.0, impl="warp")
    assert out["warp_finite"]
    assert out["warp_max_loop_gap_mm"] < 1.0
    assert out["warp_walk_dx_cm"] > 12.0


def test_cli_prints_only_json_while_a_library_logs_to_stdout(monkeypatch, capfd):
    """Warp logs to stdout from Python and from native code; the CLI's stdout stays JSON."""

    def noisy_measure_all(scene, mjx=False, warp=False):
        print("Warp 1.20.1 initialized:")
        os.write(1, b"Module _check_overflow load on device 'cpu'\n")
        return {"max_loop_gap_mm": 0.5, "asked": [scene, mjx, warp]}

    monkeypatch.setattr(A, "measure_all", noisy_measure_all)
    assert A.main(["--json", "--warp"]) == 0
    out, err = capfd.readouterr()
    assert json.loads(out) == {"max_loop_gap_mm": 0.5, "asked": [None, False, True]}
    assert "Warp 1.20.1 initialized" in err and "_check_overflow" in err
