"""The shipped policy still does what it did when it shipped, in the C MuJoCo replay.

``models/policies/scorpion_ppo.npz`` is what ``python evaluate.py`` evaluates with no
arguments; ``models/policies/scorpion_ppo.json`` records what it measured then (the paper's
protocol: 25 random starts, 1000 control steps, 5 cm margin over the last 10 s) on start seeds
that played no part in training or in choosing the checkpoint. A change to the robot, the scene
or the task math that breaks the trained gait shows up here as fewer converged runs.

The paper's criterion is 24 / 25 on seeds unseen by training and selection. The shipped policy
must meet it in its record and again here, on the record's first check seed, in the C MuJoCo
replay; and it must reproduce its recorded count there (one run of slack for floating-point
differences between CPUs) and its mean final error (within 1 cm). ``scorpion_ppo.json`` is
written by ``python -m scorpion_mjx.evaluation.ship``.
"""

from __future__ import annotations

import json

import pytest

from scorpion_mjx.evaluation.runner import default_policy_path

SHIPPED_POLICY = default_policy_path()
SHIPPED_RECORD = SHIPPED_POLICY.with_suffix(".json")
PAPER_CRITERION = 24


def _record() -> dict:
    if not SHIPPED_POLICY.exists() or not SHIPPED_RECORD.exists():
        pytest.fail(f"{SHIPPED_POLICY} and {SHIPPED_RECORD} must ship together")
    return json.loads(SHIPPED_RECORD.read_text())


def test_shipped_record_is_honest_about_the_criterion():
    rec = _record()
    seeds = rec["check"]
    assert seeds and all(s["runs"] == 25 for s in seeds.values())
    assert rec["selection_seed"] not in {int(k) for k in seeds}
    meets = all(s["converged"] >= PAPER_CRITERION for s in seeds.values())
    assert rec["meets_paper_criterion"] == meets
    assert meets, f"the shipped policy's record misses the paper's criterion: {seeds}"


@pytest.mark.timeout(1200)
def test_shipped_policy_converges_as_recorded():
    from scorpion_mjx.evaluation import run_evaluation

    rec = _record()
    seed, expected = next(iter(rec["check"].items()))
    rep = run_evaluation(policy_path=SHIPPED_POLICY, seed=int(seed), plots=False, progress=False)
    assert rep["runs"] == 25
    assert rep["converged"] >= PAPER_CRITERION, (
        f"shipped policy converged in {rep['converged']}/25 on seed {seed}; the paper's "
        f"criterion is {PAPER_CRITERION}/25"
    )
    assert rep["converged"] >= expected["converged"] - 1, (
        f"shipped policy converged in {rep['converged']}/25 on seed {seed} (recorded "
        f"{expected['converged']}/25), mean final error {rep['mean_final_error_cm']:.2f} cm"
    )
    assert abs(rep["mean_final_error_cm"] - expected["mean_final_error_cm"]) < 1.0
