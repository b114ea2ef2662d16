"""``python -m scorpion_mjx.evaluation.ship``: a swept run's pick installed with a record made
from measurements; bad input rejected before anything shipped is touched."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from test_evaluation_sweep import run_dir  # noqa: F401  (the sweep tests' two-checkpoint run)

from scorpion_mjx.evaluation.ship import ShipError, ship
from scorpion_mjx.evaluation.sweep import sweep_run

pytestmark = pytest.mark.timeout(900)

SMALL = dict(runs=2, steps=30, workers=1)


@pytest.fixture()
def swept_run(run_dir):  # noqa: F811
    config = {
        "train": {"preset": "fast", "seed": 7, "backend": "mjx", "task": {}},
        "devices": {"platform": "gpu", "devices": ["Some GPU"], "used": 1},
        "versions": {"jax": "0.0", "brax": "0.0"},
        "argv": ["train.py", "--preset", "fast", "--seed", "7"],
    }
    (run_dir / "config.json").write_text(json.dumps(config))
    sweep_run(run_dir, criterion=0, log=lambda *_: None, **SMALL)
    return run_dir


def test_ship_installs_policy_record_and_report(swept_run, tmp_path):
    dest = tmp_path / "policies" / "scorpion_ppo.npz"
    docs = tmp_path / "docs" / "shipped"
    rec = ship(
        swept_run, dest=dest, docs_dir=docs, extra_seeds=(0,), shift_phase_s=3.0,
        log=lambda *_: None, **SMALL,
    )  # fmt: skip
    assert dest.read_bytes() == (swept_run / "sweep" / "best_policy.npz").read_bytes()
    on_disk = json.loads(dest.with_suffix(".json").read_text())
    assert on_disk == json.loads(json.dumps(rec))
    assert list(rec["check"]) == ["2", "3", "0"]  # the sweep's report seeds first
    assert rec["selection_seed"] == 1 and rec["selection"]["converged"] is not None
    assert (
        rec["training"]["env_steps"] == 1000 and rec["training"]["wall_s_including_compile"] == 12.5
    )
    assert rec["training"]["command"] == "python train.py --preset fast --seed 7"
    assert "Some GPU" in rec["training"]["device"] and "2 runs" in rec["protocol"]
    counts = [c["converged"] for c in rec["check"].values()]
    assert rec["meets_paper_criterion"] == all(c >= 24 for c in counts)  # False with 2 runs
    assert (docs / "report.json").is_file() and any(docs.glob("*.png"))
    assert not docs.with_name("shipped.new").exists()


def test_ship_rejects_bad_input_and_leaves_shipped_files(swept_run, tmp_path):
    dest = tmp_path / "scorpion_ppo.npz"
    dest.write_bytes(b"the old policy")
    with pytest.raises(ShipError, match="selection seed"):
        ship(swept_run, dest=dest, docs_dir=tmp_path / "d", extra_seeds=(1,), **SMALL)
    with pytest.raises(ShipError, match="same protocol"):
        ship(swept_run, dest=dest, docs_dir=tmp_path / "d", runs=25)
    assert dest.read_bytes() == b"the old policy" and not dest.with_suffix(".json").exists()
    (swept_run / "sweep" / "sweep.json").write_text("{not json")
    with pytest.raises(ShipError, match="not readable JSON"):
        ship(swept_run, dest=dest, **SMALL)
    unswept = tmp_path / "unswept"
    unswept.mkdir()
    cli = subprocess.run(
        [sys.executable, "-m", "scorpion_mjx.evaluation.ship", str(unswept), "--dest", str(dest)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert cli.returncode == 2 and "run the sweep first" in cli.stderr
    assert dest.read_bytes() == b"the old policy"
