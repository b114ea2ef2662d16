"""Time-to-criterion benchmark records of training runs (``engine: "train"``).

A training run's time to the paper's criterion is a benchmark figure, not a timed test: this
turns finished, swept runs into records for ``docs/benchmarks/*.json`` (one file per run set),
which ``python -m scorpion_mjx.bench.report`` renders with the other benchmarks::

    python -m scorpion_mjx.evaluation.sweep RUN_DIR            # selection + unseen seeds
    python -m scorpion_mjx.training.record RUN_DIR [RUN_DIR ...] --cache cold \\
        --out docs/benchmarks/h100-2026-12-17-train-fast.json

Each record has ``engine``, ``preset``, ``impl``, ``seed``, ``device``,
``time_to_criterion_s`` (wall from process start to the first checkpoint that meets the
criterion on the selection seed, from the checkpoint's own ``process_s``), ``compile_s``,
``env_steps`` (to that checkpoint), ``converged_unseen`` (the sweep's counts on its report
seeds) and ``cache`` (``"cold"`` or ``"warm"``: whether the compilation caches were empty).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

CACHES = ("cold", "warm")
#: Keys every train record has (the issue's list, plus the bookkeeping the report needs).
REQUIRED = (
    "engine",
    "label",
    "preset",
    "impl",
    "seed",
    "device",
    "time_to_criterion_s",
    "compile_s",
    "env_steps",
    "converged_unseen",
    "cache",
    "timestamp",
    "versions",
)


class RecordError(ValueError):
    """A run directory that cannot give a train record (not swept, not a run...)."""


def _json(path: Path, what: str) -> dict[str, Any]:
    if not path.is_file():
        raise RecordError(f"{path.parent}: no {path.name} ({what})")
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise RecordError(f"{path}: not JSON ({exc})") from None


def _checkpoint_process_s(run_dir: Path, step: int) -> float | None:
    from scorpion_mjx.training.checkpoints import META_FILE, checkpoints_dir

    meta = checkpoints_dir(run_dir) / f"{step:012d}" / META_FILE
    if not meta.is_file():
        return None
    return json.loads(meta.read_text()).get("process_s")


def _last_progress_row(run_dir: Path) -> dict[str, str]:
    """The last row of the run's progress.csv ({} if it has none)."""
    import csv

    path = run_dir / "progress.csv"
    if not path.is_file():
        return {}
    rows = list(csv.DictReader(path.read_text().splitlines()))
    return rows[-1] if rows else {}


def _number(text: str | None) -> float | None:
    try:
        return float(text) if text not in (None, "") else None
    except ValueError:
        return None


def _unmet_sweep(run_dir: Path) -> dict[str, Any]:
    """A sweep's fields for a run whose in-run criterion check never met the criterion: the
    selection seed's best count, no pick, no unseen seeds (nothing to report them on)."""
    check = _json(run_dir / "criterion" / "criterion.json", "sweep it first: python -m "
                  "scorpion_mjx.evaluation.sweep RUN_DIR")  # fmt: skip
    if check.get("hit") is not None:
        raise RecordError(
            f"{run_dir}: its criterion check met the criterion; sweep it first (the unseen "
            "seeds): python -m scorpion_mjx.evaluation.sweep RUN_DIR"
        )
    counts = [c.get("converged") for c in check.get("checks") or [] if isinstance(c, dict)]
    best = max((c for c in counts if isinstance(c, int)), default=None)
    return {
        "criterion_met": False,
        "env_steps_to_criterion": None,
        "report_converged": [],
        "report_seeds": [],
        "select_seed": (check.get("spec") or {}).get("seed"),
        "pick": {"select": {"converged": best}},
    }


def build_record(run_dir: str | Path, *, cache: str, note: str = "") -> dict[str, Any]:
    """The train record of one swept run. Two kinds of run give a record without the usual
    files, so that runs which fell short are benchmark records too: one whose in-run criterion
    check (criterion/criterion.json) never met the criterion needs no sweep (status "not met",
    no unseen seeds), and one cut before it wrote timings.json (a machine taken back, a time
    limit) takes its compile time from compile_log.json and its last env steps from
    progress.csv (``cut``: true)."""
    if cache not in CACHES:
        raise RecordError(f"cache must be one of {CACHES}, got {cache!r}")
    run_dir = Path(run_dir)
    config = _json(run_dir / "config.json", "is this a training run directory?")
    cut = not (run_dir / "timings.json").is_file()
    timings = {} if cut else _json(run_dir / "timings.json", "the run has not finished")
    if (run_dir / "sweep" / "sweep.json").is_file():
        sweep = _json(run_dir / "sweep" / "sweep.json", "the sweep's result")
    else:
        sweep = _unmet_sweep(run_dir)
    train = config.get("train", {})
    impl = (config.get("mjx_impl") or {}).get("impl") or train.get("backend")
    devices = config.get("devices", {})
    step = sweep.get("env_steps_to_criterion")
    process_s = _checkpoint_process_s(run_dir, step) if step else None
    compile_log = {}
    if (run_dir / "compile_log.json").is_file():
        full = json.loads((run_dir / "compile_log.json").read_text())
        compile_log = {k: v for k, v in full.items() if not k.endswith("_events")}
    criterion = None
    if (run_dir / "criterion" / "criterion.json").is_file():
        criterion = json.loads((run_dir / "criterion" / "criterion.json").read_text()).get("hit")
    if process_s is None and step and criterion and criterion.get("step") == step:
        process_s = criterion.get("process_s")  # the checkpoints were not kept
    if cut:
        last = _last_progress_row(run_dir)
        timings = {
            "compile_s": compile_log.get("jax_total_s"),
            "wall_s": _number(last.get("wall_s")),
            "env_steps": int(_number(last.get("env_steps")) or 0) or None,
        }
    return {
        "engine": "train",
        "label": f"train.py --preset {train.get('preset')} ({impl})",
        "status": "ok" if sweep.get("criterion_met") else "not met",
        "cut": cut,
        "preset": train.get("preset"),
        "impl": impl,
        "seed": train.get("seed"),
        "device": (devices.get("devices") or ["?"])[0],
        "platform": devices.get("platform"),
        "host": devices.get("host"),
        "num_envs": train.get("num_envs"),
        "time_to_criterion_s": process_s,
        "env_steps": step,
        "compile_s": timings.get("compile_s"),
        "compile": compile_log,
        "converged_select": (sweep.get("pick") or {}).get("select", {}).get("converged"),
        "select_seed": sweep.get("select_seed"),
        "converged_unseen": sweep.get("report_converged"),
        "unseen_seeds": sweep.get("report_seeds"),
        "mean_final_error_unseen_cm": sweep.get("report_mean_final_error_cm"),
        "cache": cache,
        "run_wall_s": timings.get("wall_s"),
        "run_process_s": timings.get("process_s"),
        "train_env_steps_per_s": timings.get("env_steps_per_s"),
        "env_steps_trained": timings.get("env_steps"),
        "stopped_by_criterion_check": criterion,
        "timestamp": config.get("created"),
        "versions": config.get("versions", {}),
        "argv": config.get("argv"),
        "run_dir": run_dir.name,
        "note": note,
    }


def validate(rec: dict[str, Any]) -> list[str]:
    """Problems with one train record (empty if none)."""
    errs = [f"missing {k!r}" for k in REQUIRED if k not in rec]
    if rec.get("cache") not in CACHES:
        errs.append(f"cache {rec.get('cache')!r} not in {CACHES}")
    unseen = rec.get("converged_unseen")
    if not isinstance(unseen, list) or not all(isinstance(c, int) for c in unseen):
        errs.append("converged_unseen should be a list of counts")
    for key in ("time_to_criterion_s", "compile_s", "env_steps"):
        v = rec.get(key)
        if v is not None and not isinstance(v, int | float):
            errs.append(f"{key!r} should be a number or null")
    return errs


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m scorpion_mjx.training.record",
        description="Write the time-to-criterion records of swept training runs as one JSON "
        "file for docs/benchmarks/.",
    )
    ap.add_argument(
        "run_dirs", nargs="+", help="training run directories (swept, or never met in-run)"
    )
    ap.add_argument("--cache", required=True, choices=CACHES, help="compilation caches were")
    ap.add_argument("--note", default="", help="text kept with each record")
    ap.add_argument("--out", required=True, type=Path, help="JSON file to write")
    args = ap.parse_args(argv)
    try:
        records = [build_record(d, cache=args.cache, note=args.note) for d in args.run_dirs]
    except RecordError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(records, indent=1) + "\n")
    for r in records:
        t = r["time_to_criterion_s"]
        trained = r.get("env_steps_trained")
        print(
            f"{r['run_dir']}: seed {r['seed']}, {r['impl']}, "
            + (f"criterion at {r['env_steps']:,} env steps, {t:.1f}s" if t else "criterion not met")
            + (f" by {trained:,} env steps" if not t and trained else "")
            + (" (cut before timings.json)" if r.get("cut") else "")
            + f"; unseen {r['converged_unseen']}"
        )
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
