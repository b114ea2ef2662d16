"""Evaluate every checkpoint of a training run and find when it first met the paper's criterion.

``python -m scorpion_mjx.evaluation.sweep RUN_DIR`` exports each checkpoint of the run to a
NumPy policy, runs the paper's random-starts protocol on it in C MuJoCo with a *selection* seed,
and picks the first checkpoint that converges in at least ``--criterion`` of the runs (24 of 25,
the paper's result); if none does, the one with the most converged runs (then the lowest mean
final error). The pick is then evaluated again on *report* seeds that neither training nor the
selection saw, so the reported count is not the maximum of many noisy draws.

Why a sweep: training's own evals run the MJX env for one 50 s episode, while the paper's
criterion is 25 runs of 100 s in C MuJoCo. The run's ``progress.csv`` gives the wall time at
which each checkpoint was written (setup and compile included), so "time to criterion" is read
off the same clock the run was timed with.

Writes ``RUN_DIR/sweep/sweep.json`` (and the picked policy as ``RUN_DIR/sweep/best_policy.npz``).
A later sweep of the same run under the same protocol reuses the results in it (a checkpoint
never changes), so sweeping a resumed run evaluates only its new checkpoints.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from scorpion_mjx.evaluation.selection import (  # noqa: F401 - re-exported: the sweep's API
    REPORT_SEEDS,
    SELECT_SEED,
    SUMMARY_KEYS,
    summarize_report,
    sweep_protocol,
)


def _progress_rows(run_dir: Path) -> dict[int, dict[str, float]]:
    """progress.csv rows by env step, with ``wall_s`` summed over a resumed run's segments.

    Each training process writes ``wall_s`` from its own start, so the clock restarts at a
    ``--resume``. Where it falls from one row to the next, the earlier segment's last value
    is added to the rest (the raw value stays as ``segment_wall_s``): time to criterion then
    counts every segment's setup, compile and training, not the pause between them.
    """
    path = run_dir / "progress.csv"
    if not path.is_file():
        return {}
    from scorpion_mjx.training.progress import read_csv

    rows: dict[int, dict[str, float]] = {}
    offset, last_wall = 0.0, None
    for row in read_csv(path):
        if row.get("env_steps") is None:
            continue
        vals = {k: v for k, v in row.items() if v is not None}
        if "wall_s" in vals:
            if last_wall is not None and vals["wall_s"] < last_wall:
                offset += last_wall
            last_wall = vals["wall_s"]
            vals["segment_wall_s"] = vals["wall_s"]
            vals["wall_s"] += offset
        rows[int(row["env_steps"])] = vals
    return rows


def _rank(entry: dict[str, Any]) -> tuple[int, float]:
    """Sweep entries order by converged runs, then by lower mean final error."""
    return (entry["select"]["converged"], -entry["select"]["mean_final_error_cm"])


def _criterion_check_entries(
    run_dir: Path, out_dir: Path, protocol: dict[str, Any]
) -> dict[int, dict]:
    """Checkpoints training's own criterion check evaluated under this protocol, by step.

    ``train.py --criterion-check`` evaluates checkpoints while it trains (training/criterion.py)
    with the sweep's protocol and seed; those results are reused (their policy files copied
    next to the sweep's) instead of evaluated again.
    """
    from scorpion_mjx.training.criterion import load_results

    try:
        checks = load_results(run_dir)
    except (OSError, json.JSONDecodeError):
        return {}
    if not checks or checks.get("protocol") != protocol:
        return {}
    entries = {}
    for c in checks.get("checks") or []:
        src = Path(c.get("policy", ""))
        if "select" not in c or not src.is_file():
            continue
        step = int(c["step"])
        dst = out_dir / f"policy_{step:012d}.npz"
        if not dst.is_file():
            dst.write_bytes(src.read_bytes())
        entries[step] = {"step": step, "checkpoint": None, "select": c["select"],
                         "from_criterion_check": True}  # fmt: skip
        if c.get("confirm"):
            entries[step]["confirm"] = [
                {"seed": int(x["seed"]), "converged": int(x["converged"]), "runs": int(x["runs"])}
                for x in c["confirm"]
            ]
    return entries


def run_confirm_seeds(run_dir: str | Path) -> tuple[int, ...]:
    """The confirm seeds training's own criterion check used (``--criterion-confirm-seeds``),
    or () if it used none or made no check."""
    from scorpion_mjx.training.criterion import load_results

    try:
        checks = load_results(run_dir)
    except (OSError, json.JSONDecodeError):
        return ()
    spec = (checks or {}).get("spec") or {}
    return tuple(int(s) for s in spec.get("confirm_seeds") or ())


def _cached_entries(out_dir: Path, protocol: dict[str, Any], log: Any) -> dict[int, dict]:
    """Checkpoint results of an earlier sweep of this run under the same protocol, by step.

    A checkpoint never changes once training wrote it, so its result under the same protocol
    (runs, steps, selection seed, model path and contents) is reused instead of evaluated
    again, and a sweep with ``--min-step`` (e.g. after ``--resume``) adds to the earlier
    results instead of replacing them. Results under another protocol, or without their
    exported policy, are not reused.
    """
    path = out_dir / "sweep.json"
    if not path.is_file():
        return {}
    try:
        old = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        log(f"  {path}: not readable ({exc}); evaluating every checkpoint again")
        return {}
    if old.get("protocol") != protocol:
        return {}
    return {
        int(e["step"]): e
        for e in old.get("checkpoints") or []
        if (out_dir / f"policy_{int(e['step']):012d}.npz").is_file()
    }


def sweep_run(
    run_dir: str | Path,
    *,
    criterion: int = 24,
    runs: int = 25,
    steps: int = 1000,
    select_seed: int = SELECT_SEED,
    report_seeds: tuple[int, ...] = REPORT_SEEDS,
    model_path: str | Path | None = None,
    workers: int | None = None,
    stop_at_criterion: bool = False,
    min_step: int = 1,
    fresh: bool = False,
    every_report_seed: bool = False,
    confirm_seeds: tuple[int, ...] | None = None,
    log: Any = print,
) -> dict[str, Any]:
    """Evaluate the run's checkpoints (oldest first); return and write the sweep's results.

    Checkpoints an earlier sweep of the run evaluated under the same protocol are taken from
    its ``sweep.json`` (``fresh=True`` evaluates all again); ``min_step`` skips evaluating
    earlier checkpoints, but earlier results already in ``sweep.json`` still count.
    ``every_report_seed`` also evaluates every checkpoint on the report seeds (each entry's
    ``report``): converged runs over env steps on starts neither training nor the selection
    saw, for a curve of a run that never meets the criterion (3x the evaluations).
    ``confirm_seeds``: further start seeds a checkpoint that meets the criterion on the
    selection seed must pass too before it counts (in order, stopping at the first it fails);
    None = those training's own criterion check used (:func:`run_confirm_seeds`), so the sweep
    picks the checkpoint the run stopped at. Never a report seed.
    """
    from scorpion_mjx.evaluation import run_evaluation
    from scorpion_mjx.export import export_checkpoint
    from scorpion_mjx.training.checkpoints import CheckpointError, list_checkpoints

    run_dir = Path(run_dir).resolve()
    if select_seed in report_seeds:
        raise ValueError(f"the selection seed {select_seed} must not be a report seed")
    confirm = run_confirm_seeds(run_dir) if confirm_seeds is None else tuple(confirm_seeds)
    clash = sorted(set(confirm) & (set(report_seeds) | {select_seed}))
    if clash:
        raise ValueError(f"confirm seeds {clash} must be neither the selection nor a report seed")
    ckpts = [p for p in list_checkpoints(run_dir) if int(p.name) >= min_step]
    if not ckpts:
        raise CheckpointError(f"{run_dir}: no checkpoints to sweep")
    progress = _progress_rows(run_dir)
    out_dir = run_dir / "sweep"
    out_dir.mkdir(exist_ok=True)
    common = dict(
        runs=runs, steps=steps, model_path=model_path, plots=False, progress=False,
        workers=workers,
    )  # fmt: skip
    protocol = sweep_protocol(runs, steps, select_seed, model_path)
    cached = {}
    if not fresh:
        cached = _criterion_check_entries(run_dir, out_dir, protocol)
        cached.update(_cached_entries(out_dir, protocol, log))
    entries: list[dict[str, Any]] = []
    for ckpt in ckpts:
        step = int(ckpt.name)
        entry = cached.pop(step, None)
        reused = entry is not None
        if reused and entry.get("checkpoint") is None:  # from training's criterion check
            row = progress.get(step, {})
            entry.update(checkpoint=str(ckpt), wall_s=row.get("wall_s"),
                         train_eval_final_distance_cm=row.get("final_distance_cm"))  # fmt: skip
        if not reused:
            policy_file = out_dir / f"policy_{step:012d}.npz"
            try:
                export_checkpoint(ckpt, policy_file)
            except Exception as exc:  # a bad checkpoint is reported and skipped, not fatal
                log(f"  {ckpt.name}: cannot export ({exc}); skipped")
                continue
            rep = run_evaluation(str(policy_file), seed=select_seed, **common)
            row = progress.get(step, {})
            entry = {
                "step": step,
                "checkpoint": str(ckpt),
                "wall_s": row.get("wall_s"),
                "train_eval_final_distance_cm": row.get("final_distance_cm"),
                "select": summarize_report(rep),
            }
        if every_report_seed and "report" not in entry:
            policy_file = out_dir / f"policy_{step:012d}.npz"
            entry["report"] = [
                summarize_report(run_evaluation(str(policy_file), seed=s, **common))
                for s in report_seeds
            ]
        entries.append(entry)
        sel = entry["select"]
        hit = sel["converged"] >= criterion
        if hit and confirm:
            hit = _confirm(entry, confirm, criterion, out_dir, common)
        entry["met"] = hit
        log(
            f"  step {step:>12,}  wall {entry['wall_s'] or float('nan'):7.1f}s  "
            f"{sel['converged']:>2}/{sel['runs']} converged, mean final "
            f"{sel['mean_final_error_cm']:6.2f} cm"
            + (" (earlier sweep)" if reused else "")
            + (
                "; report seeds "
                + ", ".join(f"{r['converged']}/{r['runs']}" for r in entry["report"])
                if "report" in entry
                else ""
            )
            + "".join(
                f"; seed {c['seed']} {c['converged']}/{c['runs']}" for c in entry.get("confirm", [])
            )
            + ("  <- criterion" if hit else "")
        )
        if hit and stop_at_criterion:
            break
    if not entries:
        raise CheckpointError(f"{run_dir}: no checkpoint could be exported")
    # Earlier results before the last checkpoint visited count too (those below min_step);
    # later ones, cut off by stop_at_criterion, stay out, as they would in a fresh sweep.
    last = entries[-1]["step"]
    entries += [e for st, e in cached.items() if st < last]
    entries.sort(key=lambda e: e["step"])
    first_hit = next((e for e in entries if _met(e, criterion, confirm)), None)
    best = max(entries, key=_rank)  # the first of equals, i.e. the earliest
    pick = first_hit or best
    pick_file = out_dir / f"policy_{pick['step']:012d}.npz"
    best_file = out_dir / "best_policy.npz"
    best_file.write_bytes(pick_file.read_bytes())
    reports = []
    for s in report_seeds:
        rep = run_evaluation(str(best_file), seed=s, **common)
        reports.append(summarize_report(rep))
        log(
            f"  pick (step {pick['step']:,}) on report seed {s}: {rep['converged']}/{rep['runs']}"
            f" converged, mean final {rep['mean_final_error_cm']:.2f} cm"
        )
    result = {
        "run_dir": str(run_dir),
        "criterion": f">= {criterion} of {runs} runs converged (5 cm margin, last 10 s)",
        "select_seed": select_seed,
        "protocol": protocol,
        "report_seeds": list(report_seeds),
        "confirm_seeds": list(confirm),
        "criterion_met": first_hit is not None,
        "pick": {**pick, "reason": "first to meet the criterion" if first_hit else "best"},
        "time_to_criterion_s": first_hit["wall_s"] if first_hit else None,
        "env_steps_to_criterion": first_hit["step"] if first_hit else None,
        "report": reports,
        "report_converged": [r["converged"] for r in reports],
        "report_mean_final_error_cm": [r["mean_final_error_cm"] for r in reports],
        "checkpoints": entries,
        "policy": str(best_file),
    }
    tmp = out_dir / "sweep.json.tmp"
    tmp.write_text(json.dumps(result, indent=2, default=_json_default))
    tmp.replace(out_dir / "sweep.json")
    return result


def _confirm(
    entry: dict[str, Any], seeds: tuple[int, ...], criterion: int, out_dir: Path, common: dict
) -> bool:
    """Check ``entry`` on the confirm ``seeds`` in order (reusing results it holds, from
    training's check or an earlier sweep) until one fails; record them; True if all pass."""
    from scorpion_mjx.evaluation import run_evaluation

    done = {int(c["seed"]): c for c in entry.get("confirm", [])}
    out = []
    for s in seeds:
        c = done.get(int(s))
        if c is None:
            policy_file = out_dir / f"policy_{int(entry['step']):012d}.npz"
            rep = summarize_report(run_evaluation(str(policy_file), seed=int(s), **common))
            c = {"seed": int(s), "converged": int(rep["converged"]), "runs": int(rep["runs"])}
        out.append(c)
        if c["converged"] < criterion:
            break
    entry["confirm"] = out
    return _met(entry, criterion, seeds)


def _met(entry: dict[str, Any], criterion: int, confirm: tuple[int, ...]) -> bool:
    """``entry`` meets the criterion: the selection seed, then every confirm seed."""
    if entry["select"]["converged"] < criterion:
        return False
    if not confirm:
        return True
    by_seed = {int(c["seed"]): c for c in entry.get("confirm", [])}
    return all(s in by_seed and by_seed[s]["converged"] >= criterion for s in confirm)


def _json_default(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if hasattr(x, "item"):
        return x.item()
    return str(x)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m scorpion_mjx.evaluation.sweep",
        description="Evaluate every checkpoint of a run (C MuJoCo, the paper's 25 random "
        "starts) and report when it first met the criterion.",
    )
    ap.add_argument("run_dir", help="training run directory (with checkpoints/)")
    ap.add_argument("--criterion", type=int, default=24, help="converged runs needed (24)")
    ap.add_argument("--runs", type=int, default=25)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--select-seed", type=int, default=SELECT_SEED)
    ap.add_argument(
        "--report-seeds", default=",".join(map(str, REPORT_SEEDS)),
        help="comma-separated seeds for the picked checkpoint's report",
    )  # fmt: skip
    ap.add_argument("--model", default=None, help="scene MJCF (default: the committed one)")
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument(
        "--stop-at-criterion", action="store_true", help="stop at the first that meets it"
    )
    ap.add_argument(
        "--min-step", type=int, default=1,
        help="evaluate no checkpoint before this step (earlier results in sweep.json still count)",
    )  # fmt: skip
    ap.add_argument(
        "--fresh", action="store_true",
        help="evaluate every checkpoint again instead of reusing sweep.json's results",
    )  # fmt: skip
    ap.add_argument(
        "--confirm-seeds", default=None,
        help="comma-separated seeds a checkpoint must pass too (default: the run's own "
        "--criterion-confirm-seeds; '' = none)",
    )  # fmt: skip
    ap.add_argument(
        "--every-report-seed", action="store_true",
        help="also evaluate every checkpoint on the report seeds (a curve on unseen starts)",
    )  # fmt: skip
    args = ap.parse_args(argv)
    from scorpion_mjx.training.checkpoints import CheckpointError

    try:
        seeds = tuple(int(s) for s in args.report_seeds.split(",") if s.strip())
        confirm = (
            None
            if args.confirm_seeds is None
            else tuple(int(s) for s in args.confirm_seeds.split(",") if s.strip())
        )
        res = sweep_run(
            args.run_dir,
            criterion=args.criterion,
            runs=args.runs,
            steps=args.steps,
            select_seed=args.select_seed,
            report_seeds=seeds,
            model_path=args.model,
            workers=args.workers,
            stop_at_criterion=args.stop_at_criterion,
            min_step=args.min_step,
            fresh=args.fresh,
            every_report_seed=args.every_report_seed,
            confirm_seeds=confirm,
        )
    except (CheckpointError, ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    t = res["time_to_criterion_s"]
    print(
        f"criterion {'met' if res['criterion_met'] else 'NOT met'}"
        + (f" at {res['env_steps_to_criterion']:,} env steps, {t:.0f} s wall" if t else "")
        + f"; pick step {res['pick']['step']:,}: report seeds {res['report_seeds']} -> "
        f"{res['report_converged']} converged -> {Path(res['run_dir']) / 'sweep' / 'sweep.json'}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
