"""``python -m scorpion_mjx.evaluation.sweep``: every checkpoint of a run evaluated, the pick
re-evaluated on unseen seeds, time to criterion read from progress.csv, bad input rejected."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from test_training_checkpoints import _save

from scorpion_mjx.evaluation.sweep import sweep_run
from scorpion_mjx.training.checkpoints import CheckpointError

pytestmark = pytest.mark.timeout(600)

SMALL = dict(runs=2, steps=30, workers=1, log=lambda *_: None)


@pytest.fixture()
def run_dir(tmp_path):
    d = tmp_path / "run"
    d.mkdir()
    _save(d, 1000, seed=1)
    _save(d, 2000, seed=2)
    (d / "progress.csv").write_text(
        "env_steps,wall_s,final_distance_cm\n0,5.0,100\n1000,12.5,80\n2000,20.0,60\n"
    )
    return d


def test_sweep_picks_first_checkpoint_meeting_the_criterion(run_dir):
    res = sweep_run(run_dir, criterion=0, **SMALL)  # every checkpoint "meets" 0 of 2
    assert [e["step"] for e in res["checkpoints"]] == [1000, 2000]
    assert res["criterion_met"] and res["pick"]["step"] == 1000
    assert res["time_to_criterion_s"] == 12.5 and res["env_steps_to_criterion"] == 1000
    assert len(res["report"]) == 2 and all(r["runs"] == 2 for r in res["report"])
    assert {r["seed"] for r in res["report"]} == {2, 3}
    on_disk = json.loads((run_dir / "sweep" / "sweep.json").read_text())
    assert on_disk["pick"]["step"] == 1000
    assert (run_dir / "sweep" / "best_policy.npz").is_file()


def test_time_to_criterion_sums_the_segments_of_a_resumed_run(tmp_path):
    """A resumed run's progress.csv restarts its clock; the sweep adds the earlier segment."""
    from scorpion_mjx.evaluation.sweep import _progress_rows

    (tmp_path / "progress.csv").write_text(
        "env_steps,wall_s\n0,5.0\n1000,100.0\n2000,200.0\n3000,60.0\n4000,150.0\n"
    )
    rows = _progress_rows(tmp_path)
    assert [rows[s]["wall_s"] for s in (0, 1000, 2000, 3000, 4000)] == [5, 100, 200, 260, 350]
    assert rows[3000]["segment_wall_s"] == 60.0


def test_sweep_without_a_hit_picks_the_best(run_dir):
    res = sweep_run(run_dir, criterion=3, **SMALL)  # 3 of 2 runs: impossible
    assert not res["criterion_met"] and res["time_to_criterion_s"] is None
    sel = {e["step"]: e["select"] for e in res["checkpoints"]}
    best = max(sel, key=lambda s: (sel[s]["converged"], -sel[s]["mean_final_error_cm"]))
    assert res["pick"]["step"] == best and res["pick"]["reason"] == "best"


def test_sweep_rejects_bad_input(run_dir, tmp_path):
    with pytest.raises(ValueError, match="selection seed"):
        sweep_run(run_dir, select_seed=2, report_seeds=(2,), **SMALL)
    with pytest.raises(FileNotFoundError, match="model file not found"):
        sweep_run(run_dir, model_path=tmp_path / "no_such_scene.xml", **SMALL)
    assert not (run_dir / "sweep" / "sweep.json").exists()  # nothing written before the check
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(CheckpointError, match="no checkpoints"):
        sweep_run(empty, **SMALL)
    cli = subprocess.run(
        [sys.executable, "-m", "scorpion_mjx.evaluation.sweep", str(empty)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert cli.returncode == 2 and "no checkpoints" in cli.stderr


def test_a_second_sweep_reuses_and_keeps_earlier_results(run_dir):
    """A resumed run's sweep (--min-step) adds to sweep.json instead of replacing it."""
    first = sweep_run(run_dir, criterion=3, **SMALL)
    said: list[str] = []
    again = sweep_run(run_dir, criterion=3, min_step=2000, **{**SMALL, "log": said.append})
    assert [e["step"] for e in again["checkpoints"]] == [1000, 2000]
    assert again["checkpoints"] == first["checkpoints"]  # both reused, nothing re-evaluated
    assert sum("earlier sweep" in line for line in said) == 1  # step 2000; 1000 not visited
    on_disk = json.loads((run_dir / "sweep" / "sweep.json").read_text())
    assert [e["step"] for e in on_disk["checkpoints"]] == [1000, 2000]
    # Another protocol, or --fresh, evaluates again.
    said.clear()
    other = sweep_run(run_dir, criterion=3, **{**SMALL, "steps": 20, "log": said.append})
    assert not any("earlier sweep" in line for line in said)
    assert other["protocol"]["steps"] == 20
    said.clear()
    sweep_run(run_dir, criterion=3, fresh=True, **{**SMALL, "steps": 20, "log": said.append})
    assert not any("earlier sweep" in line for line in said)


def test_a_model_edited_in_place_is_evaluated_again(run_dir, tmp_path):
    """The cache keys on the model's contents: same path, edited file, no stale reuse."""
    import re
    import shutil

    from scorpion_mjx.paths import mjcf_dir, model_digest

    models = tmp_path / "mjcf"
    shutil.copytree(mjcf_dir(), models)
    scene = models / "scene.xml"
    small = {**SMALL, "runs": 1, "model_path": scene}
    sweep_run(run_dir, criterion=3, **small)
    said: list[str] = []
    sweep_run(run_dir, criterion=3, **{**small, "log": said.append})
    assert sum("earlier sweep" in line for line in said) == 2  # unchanged: both reused
    before = model_digest(scene)
    robot = models / "scorpion.xml"
    text, edits = re.subn(r'timestep="[^"]*"', 'timestep="0.005"', robot.read_text())
    assert edits == 1
    robot.write_text(text)  # the same path, another model
    said.clear()
    res = sweep_run(run_dir, criterion=3, **{**small, "log": said.append})
    assert not any("earlier sweep" in line for line in said)
    assert res["protocol"]["model_sha256"] == model_digest(scene) != before


def test_an_unreadable_sweep_json_is_evaluated_again(run_dir):
    sweep_run(run_dir, criterion=3, **SMALL)
    (run_dir / "sweep" / "sweep.json").write_text("{broken")
    said: list[str] = []
    res = sweep_run(run_dir, criterion=3, **{**SMALL, "log": said.append})
    assert any("not readable" in line for line in said)
    assert [e["step"] for e in res["checkpoints"]] == [1000, 2000]


def test_progress_rows_survive_a_line_cut_off_by_a_killed_run(tmp_path):
    """The sweep and the plots read progress.csv with one reader; a garbled cell is None."""
    from scorpion_mjx.evaluation.sweep import _progress_rows
    from scorpion_mjx.training.progress import read_csv

    (tmp_path / "progress.csv").write_text(
        "env_steps,wall_s,final_distance_cm\n0,5.0,100\n1000,12.5,80\n2000,2x\n"
    )
    rows = read_csv(tmp_path / "progress.csv")
    assert rows[1] == {"env_steps": 1000.0, "wall_s": 12.5, "final_distance_cm": 80.0}
    assert rows[2]["wall_s"] is None and rows[2]["final_distance_cm"] is None
    by_step = _progress_rows(tmp_path)
    assert by_step[1000]["wall_s"] == 12.5 and "wall_s" not in by_step[2000]


def test_every_report_seed_gives_each_checkpoint_its_unseen_seed_counts(run_dir):
    """``--every-report-seed``: a curve on unseen starts, for runs that never meet it."""
    res = sweep_run(run_dir, criterion=3, every_report_seed=True, **SMALL)  # 3 of 2: never
    assert not res["criterion_met"]
    for entry in res["checkpoints"]:
        assert [r["seed"] for r in entry["report"]] == [2, 3]
        assert all(r["runs"] == 2 for r in entry["report"])
    again = sweep_run(run_dir, criterion=3, every_report_seed=True, **SMALL)  # reused
    assert [e["report"] for e in again["checkpoints"]] == [e["report"] for e in res["checkpoints"]]


def test_the_sweep_reuses_training_s_own_criterion_checks(run_dir):
    """``train.py --criterion-check`` evaluated a checkpoint with the sweep's protocol: its
    result is taken as it is (here a marked one), not evaluated again; another protocol's is not."""
    from scorpion_mjx.evaluation.selection import sweep_protocol
    from scorpion_mjx.export import export_checkpoint

    checks = run_dir / "criterion"
    checks.mkdir()
    export_checkpoint(run_dir / "checkpoints" / f"{2000:012d}", checks / "p2000.npz")
    marked = {"runs": 2, "converged": 2, "mean_final_error_cm": 123.456, "seed": 1}
    record = {
        "protocol": sweep_protocol(2, 30, 1, None),
        "checks": [{"step": 2000, "policy": str(checks / "p2000.npz"), "select": marked}],
    }
    (checks / "criterion.json").write_text(json.dumps(record))
    res = sweep_run(run_dir, criterion=3, **SMALL)
    by_step = {e["step"]: e for e in res["checkpoints"]}
    assert by_step[2000]["select"]["mean_final_error_cm"] == 123.456
    assert by_step[1000]["select"]["mean_final_error_cm"] != 123.456  # evaluated here
    assert (run_dir / "sweep" / f"policy_{2000:012d}.npz").is_file()
    record["protocol"] = sweep_protocol(2, 31, 1, None)  # another protocol: not reused
    (checks / "criterion.json").write_text(json.dumps(record))
    again = sweep_run(run_dir, criterion=3, fresh=True, **SMALL)
    assert all(e["select"]["mean_final_error_cm"] != 123.456 for e in again["checkpoints"])


def test_the_sweep_honours_the_run_s_confirm_seeds(run_dir):
    """A run that stopped only where its confirm seeds passed too (``--criterion-confirm-seeds``):
    the sweep picks that checkpoint, not an earlier one that passed the selection seed alone."""
    from scorpion_mjx.evaluation.selection import sweep_protocol
    from scorpion_mjx.export import export_checkpoint

    checks = run_dir / "criterion"
    checks.mkdir()
    passed = {"runs": 2, "converged": 2, "mean_final_error_cm": 1.0, "seed": 1}
    record = {
        "protocol": sweep_protocol(2, 30, 1, None),
        "spec": {"confirm_seeds": [7]},
        "checks": [],
    }
    for step, on_7 in ((1000, 0), (2000, 2)):
        export_checkpoint(run_dir / "checkpoints" / f"{step:012d}", checks / f"p{step}.npz")
        record["checks"].append({
            "step": step, "policy": str(checks / f"p{step}.npz"), "select": passed,
            "confirm": [{"seed": 7, "converged": on_7, "runs": 2}],
        })  # fmt: skip
    (checks / "criterion.json").write_text(json.dumps(record))
    res = sweep_run(run_dir, criterion=2, **SMALL)
    assert res["confirm_seeds"] == [7] and res["pick"]["step"] == 2000
    assert res["env_steps_to_criterion"] == 2000 and res["time_to_criterion_s"] == 20.0
    by_step = {e["step"]: e for e in res["checkpoints"]}
    assert by_step[1000]["met"] is False and by_step[2000]["met"] is True
    # without confirm seeds the first checkpoint counts
    assert sweep_run(run_dir, criterion=2, confirm_seeds=(), **SMALL)["pick"]["step"] == 1000
    # a confirm seed with no recorded result is evaluated here (2 starts of 3 s: none converge)
    res = sweep_run(run_dir, criterion=2, confirm_seeds=(7, 8), **SMALL)
    assert not res["criterion_met"]
    assert [c["seed"] for c in {e["step"]: e for e in res["checkpoints"]}[2000]["confirm"]] == [
        7,
        8,
    ]
    with pytest.raises(ValueError, match="confirm seeds"):
        sweep_run(run_dir, criterion=2, confirm_seeds=(2,), **SMALL)  # a report seed
