"""Compare training runs: their eval curves on one plot and in one table.

``python -m scorpion_mjx.training.compare RUN_A RUN_B ... --out curves.png`` reads each run's
``progress.csv`` (a run directory or the CSV itself), prints the final distance and return of
every run at the env-step counts they share, and plots final distance and return against env
steps. This is how presets and task variants are compared in docs/results.md: same budget, same
axes, every run shown (not the best one alone).

Resumed runs restart their wall clock in ``progress.csv``; the table therefore compares at equal
env steps, which every run counts cumulatively.
"""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass
from pathlib import Path

from scorpion_mjx.figures import save_figure
from scorpion_mjx.training.progress import CSV_NAME, read_csv


@dataclass
class RunCurve:
    """One run's eval curve: the rows of progress.csv with an env-step count, one per step,
    in step order (``load_curve`` guarantees both)."""

    label: str
    path: Path
    rows: list[dict[str, float | None]]

    def at(self, steps: int) -> dict[str, float | None] | None:
        return next((r for r in self.rows if int(r["env_steps"]) == steps), None)

    @property
    def steps(self) -> list[int]:
        return [int(r["env_steps"]) for r in self.rows]


def load_curve(path: str | os.PathLike, label: str | None = None) -> RunCurve:
    """A run directory (with progress.csv) or a progress.csv; clear errors for anything else."""
    p = Path(path)
    csv_path = p / CSV_NAME if p.is_dir() else p
    if not csv_path.is_file():
        raise FileNotFoundError(f"no {CSV_NAME} at {csv_path}")
    try:
        all_rows = read_csv(csv_path)
    except ValueError as exc:  # bytes that are not text
        raise ValueError(f"{csv_path}: not a training progress CSV ({exc})") from exc
    rows = [r for r in all_rows if r.get("env_steps") is not None]
    if not rows and all_rows:
        raise ValueError(f"{csv_path}: not a training progress CSV (no numeric env_steps)")
    if not rows:
        raise ValueError(f"{csv_path}: no eval rows")
    # The training logger writes each step once (a resumed run's restart eval is not
    # repeated); CSVs concatenated by hand can repeat one: keep its last row.
    by_step: dict[int, dict[str, float | None]] = {}
    for r in rows:
        by_step[int(r["env_steps"])] = r
    ordered = [by_step[s] for s in sorted(by_step)]
    name = label or (p.name if p.is_dir() else p.parent.name)
    return RunCurve(name, csv_path, ordered)


def comparison_table(curves: list[RunCurve], key: str = "final_distance_cm") -> str:
    """Markdown table of ``key`` at every env-step count present in all runs."""
    shared = sorted(set.intersection(*(set(c.steps) for c in curves)))
    head = "| env steps | " + " | ".join(c.label for c in curves) + " |"
    sep = "|---:|" + "---:|" * len(curves)
    lines = [head, sep]
    for s in shared:
        cells = []
        for c in curves:
            v = c.at(s).get(key)
            cells.append("" if v is None else f"{v:.1f}")
        lines.append(f"| {s:,} | " + " | ".join(cells) + " |")
    if not shared:
        lines.append("| (no env-step count shared by all runs) |" + " |" * len(curves))
    return "\n".join(lines)


def plot_curves(curves: list[RunCurve], out: str | os.PathLike, title: str | None = None) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    for c in curves:
        for ax, key in ((ax1, "final_distance_cm"), (ax2, "eval_return")):
            pts = [(int(r["env_steps"]), r.get(key)) for r in c.rows]
            pts = [(s, v) for s, v in pts if v is not None]
            if pts:
                ax.plot([s for s, _ in pts], [v for _, v in pts], "o-", ms=3, label=c.label)
    ax1.set_ylabel("final distance to waypoint (cm)")
    ax2.set_ylabel("eval episode return")
    for ax in (ax1, ax2):
        ax.set_xlabel("env steps")
        ax.grid(alpha=0.3)
        ax.legend()
    if title:
        fig.suptitle(title)
    return save_figure(fig, out, dpi=100)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m scorpion_mjx.training.compare", description=__doc__.split("\n\n")[0]
    )
    ap.add_argument("runs", nargs="+", help="run directories or progress.csv files")
    ap.add_argument("--labels", default=None, help="comma-separated labels, one per run")
    ap.add_argument("--out", type=Path, default=None, help="PNG to write (default: none)")
    ap.add_argument("--title", default=None)
    args = ap.parse_args(argv)
    labels = args.labels.split(",") if args.labels else [None] * len(args.runs)
    if len(labels) != len(args.runs):
        ap.error(f"--labels has {len(labels)} names for {len(args.runs)} runs")
    try:
        curves = [load_curve(p, lab) for p, lab in zip(args.runs, labels, strict=True)]
    except (FileNotFoundError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print("final distance to the waypoint (cm), Brax in-training eval:")
    print(comparison_table(curves))
    if args.out:
        print(f"plot: {plot_curves(curves, args.out, args.title)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
