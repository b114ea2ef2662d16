"""The scenario table: the paper's random-starts protocol once per scenario, engine and
controller, on the same starts, as one JSON, one markdown table and one plot.

Rows are scenarios (``scorpion_mjx.scenarios``: a preset such as ``friction`` at its stated
severity, or ``kind:param=value``); columns are controllers: the heading-controller baseline
(what the mechanism can do with a hand-written gait), the shipped nominal policy, and any
other policy file (a robust policy). Each cell: converged / runs, mean and median final
error, time to the margin (mean over the runs that reached it), and the runs that ended on
invalid physics (NaN, a flipped body, MuJoCo's bad-QACC warning). With two engines (C MuJoCo
and PyBullet), the table also gives their difference per scenario. Every cell draws its starts
from the same seed, so a difference between cells is the scenario's, the controller's or the
engine's, never the starts'.

``python evaluate.py --scenario friction,payload --engines mujoco,pybullet`` is its command
line; :func:`run_table` and :func:`write_table` its API.
"""

from __future__ import annotations

import dataclasses
import datetime
import math
import os
import platform
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from scorpion_mjx.evaluation import protocols

TABLE_NAME = "scenario_table"
#: The cells of a table being made (``run_table(partial_path=...)``, ``evaluate.py --resume``).
PARTIAL_NAME = "scenario_table.partial.json"
ENGINE_TITLES: dict[str, str] = {"mujoco": "C MuJoCo", "mjx": "MJX", "pybullet": "PyBullet"}
#: What a cell keeps of a protocol result.
CELL_KEYS: tuple[str, ...] = (
    "runs",
    "converged",
    "mean_final_error_cm",
    "median_final_error_cm",
    "max_final_error_cm",
    "reached_margin_runs",
    "mean_time_to_margin_s",
    "median_time_to_margin_s",
    "invalid_physics_runs",
    "loop_gap_max_mm",
    "loop_gap_mean_mm",
)


@dataclasses.dataclass(frozen=True)
class Column:
    """A controller column: ``kind`` "heading" or "policy" (with ``policy_path``; None = the
    shipped policy)."""

    label: str
    kind: str
    policy_path: str | None = None


def make_columns(
    heading: bool = True, policies: Sequence[str | None] | None = None
) -> list[Column]:
    """The heading baseline (if ``heading``) and one column per policy file (None = the
    shipped policy, ``models/policies/scorpion_ppo.npz``)."""
    from scorpion_mjx.evaluation.runner import EvaluationError, default_policy_path

    cols = [Column("heading", "heading")] if heading else []
    for path in policies or []:
        p = Path(path) if path is not None else default_policy_path()
        shipped = path is None or p.resolve() == default_policy_path().resolve()
        label = f"{p.stem} (shipped)" if shipped else p.stem
        if any(c.label == label for c in cols):
            label = f"{label} [{len(cols)}]"
        cols.append(Column(label, "policy", str(p)))
    if not cols:
        raise EvaluationError("the scenario table needs at least one controller column")
    return cols


def _controller(col: Column) -> tuple[Any, Any, dict[str, Any]]:
    from scorpion_mjx.evaluation.runner import make_controller

    return make_controller(col.kind, col.policy_path)


def cell_of(result: dict[str, Any]) -> dict[str, Any]:
    """A table cell from a ``protocols.random_starts`` result."""
    cell = {k: result.get(k) for k in CELL_KEYS}
    cell["status"] = "ok"
    cell["final_errors_cm"] = [r["final_error_cm"] for r in result["per_run"]]
    cell["wall_time_s"] = result.get("wall_time_s")
    return cell


def run_table(
    items: Sequence[tuple[str, Any]],
    columns: Sequence[Column],
    *,
    engines: Sequence[str] = ("mujoco",),
    model_path: str | os.PathLike | None = None,
    runs: int = 25,
    steps: int = 1000,
    seed: int = 0,
    margin_cm: float = 5.0,
    window_s: float = 10.0,
    workers: int | None = None,
    bullet_settings: Any = None,
    progress: bool = True,
    partial_path: str | os.PathLike | None = None,
    resume: bool = False,
) -> dict[str, Any]:
    """Run the random-starts protocol for every (scenario, engine, column); return the table.

    ``items``: (row name, scenario) pairs (``cli.scenario_items`` makes them from text).
    A scenario an engine cannot run (PyBullet cannot mirror every model field) gets a cell
    with ``status`` "unsupported" and the reason, instead of failing the table.

    ``partial_path``: after every cell the cells so far are written there (a long table on a
    busy machine should not be lost to one crash); with ``resume``, cells are reused from that
    file and from a finished table beside it (``scenario_table.json``) where they were made
    with the same protocol, the same model (its digest, wherever it lies), the same PyBullet
    settings and the same controller (the policy file's SHA-256, or the heading controller's
    parameters): a table can be extended by a column or a row without running the rest again.
    """
    from scorpion_mjx.evaluation import runner
    from scorpion_mjx.paths import scene_path

    for e in engines:
        if e not in protocols.ENGINES:
            raise runner.EvaluationError(f"unknown engine {e!r}; expected {protocols.ENGINES}")
    model_path = Path(model_path) if model_path is not None else scene_path()
    loaded = [(col, *_controller(col)) for col in columns]
    for _, _, cfg, _ in loaded:
        runner.check_model(model_path, cfg)
    protocol = {
        "name": "random-starts",
        "runs": runs,
        "steps": steps,
        "seed": seed,
        "margin_cm": margin_cm,
        "window_s": window_s,
    }
    settings = None
    if "pybullet" in engines:
        from scorpion_mjx.evaluation.bullet_replay import BulletSettings

        settings = dataclasses.asdict(bullet_settings or BulletSettings())
    # What a cell's result depends on besides its scenario, engine and column.
    from scorpion_mjx.paths import model_digest

    context = {
        "protocol": protocol,
        "model_sha256": model_digest(model_path),
        "bullet_settings": settings,
    }
    column_ids = {col.label: column_id(col, meta) for col, _, _, meta in loaded}
    done: dict[str, Any] = {}
    if resume and partial_path is not None:
        done = reusable_cells(
            [Path(partial_path), Path(partial_path).parent / f"{TABLE_NAME}.json"],
            context,
            column_ids,
        )
    t_start = time.perf_counter()
    rows = []
    for name, scenario in items:
        row: dict[str, Any] = {
            "scenario": name,
            "label": scenario.label(),
            "summary": "; ".join(p.summary for p in scenario.parts()) or scenario.summary,
            "cells": {},
        }
        for engine in engines:
            cells: dict[str, Any] = {}
            reason = _unsupported(engine, model_path, scenario)
            for col, ctl, cfg, _ in loaded:
                if reason:
                    cells[col.label] = {"status": "unsupported", "reason": reason}
                    continue
                key = f"{name} | {scenario.label()} | {engine} | {col.label}"
                if key in done:
                    cells[col.label] = done[key]
                    continue
                t0 = time.perf_counter()
                res, _ = protocols.random_starts(
                    engine,
                    model_path,
                    cfg,
                    ctl,
                    runs=runs,
                    steps=steps,
                    seed=seed,
                    margin_cm=margin_cm,
                    window_s=window_s,
                    progress=progress,
                    workers=workers,
                    scenario=scenario,
                    bullet_settings=bullet_settings,
                )
                res["wall_time_s"] = time.perf_counter() - t0
                cells[col.label] = done[key] = cell_of(res)
                if partial_path is not None:
                    from scorpion_mjx.evaluation.runner import write_json_atomic

                    write_json_atomic(
                        {**context, "column_ids": column_ids, "cells": done}, partial_path
                    )
                if progress:
                    print(
                        f"  {name:>20} | {engine:>8} | {col.label}: {_cell_text(cells[col.label])}"
                    )
            row["cells"][engine] = cells
        rows.append(row)
    table = {
        "protocol": protocol,
        "engines": list(engines),
        "columns": [
            dataclasses.asdict(c) | {"id": column_ids[c.label], "metadata": d}
            for c, _, _, d in loaded
        ],
        "model_path": str(model_path.resolve()),
        "model_sha256": context["model_sha256"],
        "rows": rows,
        "wall_time_s": time.perf_counter() - t_start,
        "versions": runner._versions(),
        "machine": {"platform": platform.platform(), "cpu_count": os.cpu_count()},
        "created": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }
    if settings is not None:
        table["bullet_settings"] = settings
    return table


def column_id(col: Column, metadata: dict[str, Any]) -> str:
    """What a column's cells depend on: the policy file's SHA-256, or for the heading
    controller the SHA-256 of its parameters and task settings (``metadata``)."""
    import hashlib
    import json

    if col.kind == "policy" and col.policy_path is not None:
        return "sha256:" + hashlib.sha256(Path(col.policy_path).read_bytes()).hexdigest()
    text = json.dumps({"kind": col.kind, "metadata": metadata}, sort_keys=True, default=str)
    return "sha256:" + hashlib.sha256(text.encode()).hexdigest()


def reusable_cells(
    paths: Sequence[str | os.PathLike], context: dict[str, Any], column_ids: dict[str, str]
) -> dict[str, Any]:
    """Cells of earlier tables (partial files or finished tables) at ``paths`` that were made
    in the same ``context`` (protocol, model digest, PyBullet settings) by a controller with the
    same :func:`column_id`, keyed ``"row | scenario label | engine | column"``. Files that are
    missing, unreadable or from another context give none."""
    import json

    cells: dict[str, Any] = {}
    for path in paths:
        try:
            data = json.loads(Path(path).read_text())
        except (OSError, ValueError):
            continue
        if not isinstance(data, dict) or any(data.get(k) != v for k, v in context.items()):
            continue
        if "rows" in data:  # a finished table
            ids = {c.get("label"): c.get("id") for c in data.get("columns", [])}
            found = {
                f"{row['scenario']} | {row['label']} | {engine} | {label}": cell
                for row in data["rows"]
                for engine, by_col in row.get("cells", {}).items()
                for label, cell in by_col.items()
                if cell.get("status") == "ok"
            }
        else:
            ids = data.get("column_ids", {})
            found = dict(data.get("cells", {}))
        for key, cell in found.items():
            label = key.rsplit(" | ", 1)[-1]
            if label in column_ids and ids.get(label) == column_ids[label]:
                cells.setdefault(key, cell)
    return cells


def _unsupported(engine: str, model_path: Path, scenario: Any) -> str | None:
    if engine != "pybullet":
        return None
    from scorpion_mjx.evaluation.bullet_replay import BulletScenarioError, check_supported

    try:
        check_supported(model_path, scenario)
    except BulletScenarioError as exc:
        return str(exc)
    return None


# ------------------------------------------------------------------------------ output
def _f(x: Any, nd: int = 1) -> str:
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.{nd}f}"


def _cell_text(cell: dict[str, Any]) -> str:
    if cell.get("status") != "ok":
        return "n/a"
    text = (
        f"{cell['converged']}/{cell['runs']} · {_f(cell['mean_final_error_cm'])} / "
        f"{_f(cell['median_final_error_cm'])} cm · {_f(cell['mean_time_to_margin_s'], 0)} s"
    )
    if cell["invalid_physics_runs"]:
        text += f" · **{cell['invalid_physics_runs']} invalid**"
    return text


def format_markdown(table: dict[str, Any]) -> str:
    """The table as markdown: one table per engine, then the engines' difference."""
    pr = table["protocol"]
    cols = [c["label"] for c in table["columns"]]
    lines = [
        f"Protocol: {pr['name']}, {pr['runs']} runs x {pr['steps']} control steps "
        f"({pr['steps'] * 0.1:g} s), start seed {pr['seed']} (the same starts in every cell), "
        f"margin {pr['margin_cm']:g} cm held for the last {pr['window_s']:g} s.",
        "",
        "Cell: converged / runs · mean / median final error · mean time to the margin (runs "
        "that reached it) · runs ended on invalid physics (NaN, flipped, bad QACC), if any.",
    ]
    for engine in table["engines"]:
        lines += ["", f"### {ENGINE_TITLES.get(engine, engine)}", ""]
        lines.append("| scenario | parameters | " + " | ".join(cols) + " |")
        lines.append("|---|---|" + "---|" * len(cols))
        notes = []
        for row in table["rows"]:
            cells = row["cells"][engine]
            texts = []
            for c in cols:
                cell = cells[c]
                texts.append(_cell_text(cell))
                if cell.get("status") == "unsupported" and cell["reason"] not in notes:
                    notes.append(cell["reason"])
            lines.append(f"| {row['scenario']} | `{row['label']}` | " + " | ".join(texts) + " |")
        if engine == "pybullet":
            gaps = [
                row["cells"][engine][c].get("loop_gap_max_mm")
                for row in table["rows"]
                for c in cols
                if row["cells"][engine][c].get("status") == "ok"
            ]
            gaps = [g for g in gaps if g is not None]
            if gaps:
                lines += ["", f"PyBullet's largest loop gap over all cells: {max(gaps):.1f} mm."]
        for n in notes:
            lines += ["", f"n/a: {n}"]
    if len(table["engines"]) >= 2:
        a, b = table["engines"][:2]
        ta, tb = ENGINE_TITLES.get(a, a), ENGINE_TITLES.get(b, b)
        lines += [
            "",
            f"### {tb} minus {ta}",
            "",
            f"Converged runs and mean final error (cm), {tb} minus {ta}, per controller.",
            "",
            "| scenario | " + " | ".join(cols) + " |",
            "|---|" + "---|" * len(cols),
        ]
        for row in table["rows"]:
            texts = []
            for c in cols:
                ca, cb = row["cells"][a][c], row["cells"][b][c]
                if ca.get("status") != "ok" or cb.get("status") != "ok":
                    texts.append("n/a")
                    continue
                dconv = cb["converged"] - ca["converged"]
                ma, mb = ca["mean_final_error_cm"], cb["mean_final_error_cm"]
                derr = _f(mb - ma) if ma is not None and mb is not None else "-"
                texts.append(f"{dconv:+d} runs, {derr} cm")
            lines.append(f"| {row['scenario']} | " + " | ".join(texts) + " |")
    return "\n".join(lines) + "\n"


def plot_table(table: dict[str, Any], path: str | os.PathLike) -> Path:
    """Scenarios x controllers, one panel per engine: colour = converged fraction, text =
    converged runs and mean final error."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    cols = [c["label"] for c in table["columns"]]
    rows = [r["scenario"] for r in table["rows"]]
    engines = table["engines"]
    fig, axes = plt.subplots(
        1,
        len(engines),
        figsize=(1.0 + 2.0 * len(cols) * len(engines) + 1.5, 0.8 + 0.38 * len(rows)),
        squeeze=False,
        sharey=True,
    )
    runs = table["protocol"]["runs"]
    for ax, engine in zip(axes[0], engines, strict=True):
        frac = np.full((len(rows), len(cols)), np.nan)
        for i, row in enumerate(table["rows"]):
            for j, c in enumerate(cols):
                cell = row["cells"][engine][c]
                if cell.get("status") == "ok":
                    frac[i, j] = cell["converged"] / cell["runs"]
                    text = f"{cell['converged']}  ({_f(cell['mean_final_error_cm'])} cm)"
                    if cell["invalid_physics_runs"]:
                        text += f" !{cell['invalid_physics_runs']}"
                else:
                    text = "n/a"
                ax.text(j, i, text, ha="center", va="center", fontsize=8)
        ax.imshow(frac, cmap="RdYlGn", vmin=0.0, vmax=1.0, aspect="auto")
        ax.set_xticks(range(len(cols)), cols, rotation=15, fontsize=8)
        ax.set_yticks(range(len(rows)), rows, fontsize=8)
        ax.set_title(f"{ENGINE_TITLES.get(engine, engine)}: converged of {runs}", fontsize=9)
    fig.text(
        0.01,
        0.005,
        "cell: converged runs (mean final error); !k: k runs ended on invalid physics",
        fontsize=7,
    )
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_table(table: dict[str, Any], out_dir: str | os.PathLike, plot: bool = True) -> list[Path]:
    """``scenario_table.json`` (written last, atomically), ``.md`` and (``plot``) ``.png``;
    the partial file of :func:`run_table` (``PARTIAL_NAME``) is removed."""
    from scorpion_mjx.evaluation.runner import check_writable, write_json_atomic

    out = check_writable(out_dir)
    files = []
    md = out / f"{TABLE_NAME}.md"
    md.write_text(format_markdown(table))
    files.append(md)
    if plot:
        files.append(plot_table(table, out / f"{TABLE_NAME}.png"))
    path = out / f"{TABLE_NAME}.json"
    write_json_atomic(table, path)
    files.append(path)
    (out / PARTIAL_NAME).unlink(missing_ok=True)
    return files


def scenario_videos(
    table: dict[str, Any], columns: Sequence[Column], out_dir: str | os.PathLike, steps: int = 300
) -> list[Path]:
    """A short video (and a still) per scenario: run 0's start in C MuJoCo, driven by the last
    column's controller (the policy, where there is one), the first ``steps`` control steps."""
    import numpy as np

    from scorpion_mjx import scenarios
    from scorpion_mjx.evaluation import video
    from scorpion_mjx.evaluation.runner import EvaluationError

    out = Path(out_dir)
    col = columns[-1]
    ctl, cfg, _ = _controller(col)
    xy, yaw = protocols.draw_starts(1, table["protocol"]["seed"], cfg)
    n = min(steps, table["protocol"]["steps"])
    targets = np.zeros((n, 2))
    files = []
    for row in table["rows"]:
        scenario = scenarios.parse(row["scenario"])
        stem = out / f"scenario_{_slug(row['scenario'])}"
        try:
            mp4 = video.record_run(
                table["model_path"], cfg, ctl, xy[0], float(yaw[0]), targets, stem,
                scenario=scenario, still_path=stem,
            )  # fmt: skip
        except RuntimeError as exc:
            raise EvaluationError(str(exc)) from exc
        files += [mp4, stem.with_suffix(".png")]
    return files


def _slug(name: str) -> str:
    """A file name stem for a scenario spelling ('.' too is replaced: "friction_0.5" must not
    lose ".5" as a suffix)."""
    return "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in name)
