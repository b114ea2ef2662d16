"""Ship a swept checkpoint as the project's policy, with a record written from measurements.

``python -m scorpion_mjx.evaluation.ship RUN_DIR`` takes the checkpoint that
``python -m scorpion_mjx.evaluation.sweep RUN_DIR`` picked (``RUN_DIR/sweep/sweep.json``) and

1. copies its policy to ``models/policies/scorpion_ppo.npz`` (what ``python evaluate.py``
   evaluates with no arguments);
2. evaluates it on the ``--extra-seeds`` (default: seed 0, evaluate.py's default) beside the
   sweep's report seeds, none of which may be the selection seed;
3. runs the full evaluation (both protocols, plots) on the first report seed into
   ``docs/shipped_policy/``;
4. writes ``models/policies/scorpion_ppo.json``: how it was trained (the run's own command line,
   device, env steps and wall clock to the checkpoint), how it was selected, the per-seed
   results and ``meets_paper_criterion`` computed from them.

Why a command and not a hand-written record: ``tests/test_shipped_policy.py`` holds the policy
to this record in CI, so every number in it must come from a run someone can repeat.
Nothing is replaced until every evaluation has finished: an error leaves the shipped files as
they were.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path
from typing import Any

from scorpion_mjx.evaluation.runner import default_policy_path, write_json_atomic
from scorpion_mjx.evaluation.sweep import SUMMARY_KEYS, summarize_report

PAPER_CRITERION = 24


def protocol_text(runs: int = 25, steps: int = 1000) -> str:
    return (
        f"random-starts: {runs} runs, {steps} control steps ({steps / 10:g} s), converged = "
        "within 5 cm over the last 10 s; C MuJoCo replay"
    )


class ShipError(RuntimeError):
    """The run cannot be shipped (no sweep, no pick, seeds mixed up)."""


def _load_json(path: Path, what: str) -> dict[str, Any]:
    if not path.is_file():
        raise ShipError(f"{path}: missing ({what})")
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise ShipError(f"{path}: not readable JSON ({exc})") from exc


def _device(config: dict[str, Any]) -> str:
    dev = config.get("devices") or {}
    names = dev.get("devices") or []
    used = dev.get("used") or len(names) or 1
    name = names[0] if names else dev.get("platform", "unknown device")
    backend = (config.get("train") or {}).get("backend", "?")
    return f"{used} x {name} ({dev.get('platform', '?')}, {backend} backend)"


def build_record(
    run_dir: Path,
    sweep: dict[str, Any],
    config: dict[str, Any],
    checks: dict[int, dict[str, Any]],
    policy_name: str,
    protocol: str | None = None,
) -> dict[str, Any]:
    """The shipped policy's record, from the run's config, its sweep and the seed checks."""
    pick = sweep["pick"]
    select_seed = int(sweep["select_seed"])
    if select_seed in checks:
        raise ShipError(f"seed {select_seed} chose the checkpoint; it cannot also check it")
    train = config.get("train") or {}
    argv = config.get("argv") or []
    versions = config.get("versions") or {}
    return {
        "policy": policy_name,
        "what": (
            f"Brax PPO, preset {train.get('preset', '?')} "
            f"(observation {(train.get('task') or {}).get('observation', 'paper')}), "
            f"training seed {train.get('seed', '?')}, checkpoint at {pick['step']:,} env steps"
        ),
        "training": {
            "run": run_dir.name,
            "command": "python " + " ".join(argv) if argv else None,
            "device": _device(config),
            "versions": {k: versions.get(k) for k in ("jax", "brax", "mujoco", "mujoco-mjx")},
            "env_steps": int(pick["step"]),
            "wall_s_including_compile": pick.get("wall_s"),
            "wall_note": "the run's own clock (progress.csv) when the checkpoint was written: "
            "setup, compile, training and the training-time evals",
        },
        "selection": {
            "how": "python -m scorpion_mjx.evaluation.sweep: "
            + (pick.get("reason") or "pick")
            + f" ({sweep.get('criterion', '')}) on the selection seed",
            "seed": select_seed,
            **{k: pick["select"].get(k) for k in SUMMARY_KEYS if k != "seed"},
        },
        "selection_seed": select_seed,
        "protocol": protocol or protocol_text(),
        "check": {str(s): checks[s] for s in checks},
        "meets_paper_criterion": all(c["converged"] >= PAPER_CRITERION for c in checks.values()),
    }


def ship(
    run_dir: str | Path,
    *,
    dest: str | Path | None = None,
    docs_dir: str | Path = "docs/shipped_policy",
    extra_seeds: tuple[int, ...] = (0,),
    workers: int | None = None,
    runs: int = 25,
    steps: int = 1000,
    shift_phase_s: float = 200.0,
    log: Any = print,
) -> dict[str, Any]:
    """Evaluate the sweep's pick, then install it, its record and its report; return the record.

    ``runs``, ``steps`` and ``shift_phase_s`` are the paper's protocol; they must match the
    sweep's (tests use small ones).
    """
    from scorpion_mjx.evaluation import run_evaluation

    run_dir = Path(run_dir).resolve()
    sweep = _load_json(run_dir / "sweep" / "sweep.json", "run the sweep first")
    config = _load_json(run_dir / "config.json", "the run's config")
    src = Path(sweep.get("policy") or run_dir / "sweep" / "best_policy.npz")
    if not src.is_file() or not sweep.get("pick"):
        raise ShipError(f"{run_dir}: the sweep has no picked policy ({src})")
    if sweep["pick"]["select"].get("runs") != runs:
        raise ShipError(
            f"the sweep evaluated {sweep['pick']['select'].get('runs')} runs per seed; "
            f"shipping checks {runs}: sweep and ship with the same protocol"
        )
    select_seed = int(sweep["select_seed"])
    checks: dict[int, dict[str, Any]] = {}
    for rep in sweep.get("report") or []:
        checks[int(rep["seed"])] = summarize_report(rep)
    for s in extra_seeds:
        if s == select_seed:
            raise ShipError(f"extra seed {s} is the selection seed")
        if s in checks:
            continue
        rep = run_evaluation(
            str(src), seed=s, runs=runs, steps=steps, plots=False, progress=False,
            workers=workers,
        )  # fmt: skip
        checks[s] = summarize_report(rep)
        log(f"  seed {s}: {rep['converged']}/{rep['runs']} converged, "
            f"mean final {rep['mean_final_error_cm']:.2f} cm")  # fmt: skip
    if not checks:
        raise ShipError("no unseen seed to check the policy on")
    dest = Path(dest) if dest else default_policy_path()
    record = build_record(run_dir, sweep, config, checks, dest.name, protocol_text(runs, steps))

    first_seed = next(iter(checks))
    staging = Path(docs_dir).with_name(Path(docs_dir).name + ".new")
    shutil.rmtree(staging, ignore_errors=True)
    run_evaluation(
        str(src), seed=first_seed, protocol="all", runs=runs, steps=steps,
        shift_phase_s=shift_phase_s, out_dir=staging, progress=False, workers=workers,
    )  # fmt: skip

    # Everything measured: install (the policy, then its record, then the report folder).
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.with_name(dest.name + ".tmp")
    shutil.copyfile(src, tmp)
    tmp.replace(dest)
    write_json_atomic(record, dest.with_suffix(".json"))
    shutil.rmtree(docs_dir, ignore_errors=True)
    staging.replace(docs_dir)
    return record


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m scorpion_mjx.evaluation.ship",
        description="Install a swept run's picked policy as models/policies/scorpion_ppo.npz "
        "with a record of how it was trained, selected and checked.",
    )
    ap.add_argument("run_dir", help="training run directory, already swept")
    ap.add_argument("--dest", default=None, help="policy path (default: the shipped policy)")
    ap.add_argument("--docs", default="docs/shipped_policy", help="report and plots folder")
    ap.add_argument(
        "--extra-seeds", default="0", help="comma-separated unseen seeds to add (default 0)"
    )
    ap.add_argument("--workers", type=int, default=None)
    args = ap.parse_args(argv)
    try:
        seeds = tuple(int(s) for s in args.extra_seeds.split(",") if s.strip())
        rec = ship(
            args.run_dir, dest=args.dest, docs_dir=args.docs, extra_seeds=seeds,
            workers=args.workers,
        )  # fmt: skip
    except (ShipError, ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    counts = {s: c["converged"] for s, c in rec["check"].items()}
    print(
        f"shipped {rec['policy']}: {rec['training']['env_steps']:,} env steps; converged on "
        f"unseen seeds {counts}; meets the paper's criterion: {rec['meets_paper_criterion']}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
