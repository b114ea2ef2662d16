"""Benchmark records -> printed tables, ``docs/benchmarks.md`` and a log-log plot.

``python -m scorpion_mjx.bench.report [FILE.json ...]`` (default: ``docs/benchmarks/*.json``)
regenerates ``docs/benchmarks.md`` and ``docs/images/bench_steps_per_s.png`` from the committed
JSON files (each a list of records written by ``python -m scorpion_mjx.bench --out``).
``--check`` only validates the files; ``--table`` prints the tables.
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import sys
from collections import defaultdict
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from scorpion_mjx.bench.common import NULLABLE_FIELDS, RECORD_TYPES
from scorpion_mjx.figures import save_figure
from scorpion_mjx.paths import REPO_ROOT

DOCS_PAGE = REPO_ROOT / "docs" / "benchmarks.md"
PLOT_PATH = REPO_ROOT / "docs" / "images" / "bench_steps_per_s.png"
RESULTS_GLOB = str(REPO_ROOT / "docs" / "benchmarks" / "*.json")
#: Stage profiles (``python -m scorpion_mjx.bench.stages --out ...``), one JSON record a file.
STAGES_GLOB = str(REPO_ROOT / "docs" / "benchmarks" / "stages" / "*.json")

STATUSES = ("ok", "oom", "error", "timeout", "skipped")


# ----------------------------------------------------------------------------------------
# loading and validation
# ----------------------------------------------------------------------------------------
def load(paths: Iterable[str | os.PathLike]) -> list[dict[str, Any]]:
    records: list[dict[str, Any]] = []
    for path in paths:
        data = json.loads(Path(path).read_text())
        if isinstance(data, dict):
            data = data.get("records", [])
        if not isinstance(data, list):
            raise ValueError(f"{path}: expected a JSON list of records")
        for rec in data:
            rec = dict(rec)
            rec.setdefault("source", Path(path).name)
            records.append(rec)
    return records


def validate_record(rec: dict[str, Any]) -> list[str]:
    """Problems with one record (empty if it matches the schema)."""
    errs = []
    for key, typ in RECORD_TYPES.items():
        if key not in rec:
            errs.append(f"missing {key!r}")
        elif key in NULLABLE_FIELDS:
            if rec[key] is not None and not isinstance(rec[key], int | float):
                errs.append(f"{key!r} should be a number or null")
        elif not isinstance(rec[key], typ):
            errs.append(f"{key!r} should be {typ.__name__}, got {type(rec[key]).__name__}")
    if rec.get("status") not in STATUSES:
        errs.append(f"status {rec.get('status')!r} not in {STATUSES}")
    if rec.get("status") == "ok":
        for key in ("physics_steps_per_s", "env_steps_per_s"):
            v = rec.get(key)
            if not isinstance(v, int | float) or not v > 0:
                errs.append(f"ok record with {key}={v!r}")
    return errs


# ----------------------------------------------------------------------------------------
# formatting
# ----------------------------------------------------------------------------------------
def _rate(x: Any) -> str:
    if not isinstance(x, int | float) or x <= 0:
        return "-"
    if x >= 1e6:
        return f"{x / 1e6:.2f}M"
    if x >= 1e4:
        return f"{x / 1e3:.0f}k"
    if x >= 1e3:
        return f"{x / 1e3:.1f}k"
    return f"{x:.0f}"


def _mem(x: Any) -> str:
    if not isinstance(x, int | float) or x <= 0:
        return "-"
    return f"{x / 2**30:.2f} GiB" if x >= 2**30 else f"{x / 2**20:.0f} MiB"


def _secs(x: Any) -> str:
    return "-" if not isinstance(x, int | float) else f"{x:.1f}"


def _label(rec: dict[str, Any]) -> str:
    label = rec.get("label") or rec.get("engine", "?")
    if rec.get("xla_flags"):
        label += f" [XLA_FLAGS={rec['xla_flags']}]"
    return label


COLUMNS = (
    ("engine", lambda r: _label(r)),
    ("num_envs", lambda r: f"{r.get('num_envs', 0):,}"),
    ("ctrl steps", lambda r: str(r.get("timed_control_steps") or r.get("control_steps") or "-")),
    ("env steps/s", lambda r: _rate(r.get("env_steps_per_s"))),
    ("physics steps/s", lambda r: _rate(r.get("physics_steps_per_s"))),
    ("compile s", lambda r: _secs(r.get("compile_s"))),
    ("peak mem", lambda r: _mem(r.get("peak_mem_bytes"))),
    ("NaN", lambda r: "-" if r.get("nan_count") is None else str(r["nan_count"])),
    ("status", lambda r: r.get("status", "?")),
)


def by_device(records: Iterable[dict[str, Any]]) -> dict[str, list[dict[str, Any]]]:
    """Records grouped by the device that ran them, one report section each.

    CPU records (C MuJoCo, PyBullet) name only the CPU model and core count, which two GPU
    hosts can share while being different machines; they are keyed by the host CPU's details
    too and titled by the GPUs measured on that host, so the host of the H100 runs and the
    host of the H200 runs get sections of their own."""
    records = [r for r in records if r.get("num_envs", 0) > 0]  # drop "engine unavailable"

    def host(rec: dict[str, Any]) -> tuple[str, Any]:
        return str(rec.get("cpu_detail", "")), rec.get("cpu_count")

    gpus_of_host: dict[tuple[str, Any], set[str]] = defaultdict(set)
    for rec in records:
        if rec.get("platform") == "gpu" and rec.get("cpu_detail"):
            gpus_of_host[host(rec)].add(rec.get("device", "?"))
    groups: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for rec in records:
        key = rec.get("device", "?")
        gpus = gpus_of_host.get(host(rec), set())
        if rec.get("platform") != "gpu" and gpus:
            key = f"{key}, host of the {' / '.join(sorted(gpus))} runs"
        groups[key].append(rec)
    return dict(groups)


def format_table(records: Iterable[dict[str, Any]]) -> str:
    """Plain-text tables, one per device."""
    out = []
    for device, recs in by_device(records).items():
        rows = [[f(r) for _, f in COLUMNS] for r in recs]
        head = [c for c, _ in COLUMNS]
        widths = [max(len(h), *(len(row[i]) for row in rows)) for i, h in enumerate(head)]
        out.append(f"device: {device}")
        out.append("  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)))
        out.append("  ".join("-" * w for w in widths))
        for row in rows:
            out.append("  ".join(v.ljust(w) for v, w in zip(row, widths, strict=True)))
        out.append("")
    skipped = [r for r in records if r.get("num_envs", 0) <= 0]
    for r in skipped:
        out.append(f"{r.get('engine')}: {r.get('status')} - {r.get('message')}")
    return "\n".join(out).rstrip()


def markdown_table(records: list[dict[str, Any]]) -> str:
    head = [c for c, _ in COLUMNS]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for r in records:
        lines.append("| " + " | ".join(f(r) for _, f in COLUMNS) + " |")
    return "\n".join(lines)


# ----------------------------------------------------------------------------------------
# plot
# ----------------------------------------------------------------------------------------
def plot(records: list[dict[str, Any]], path: str | os.PathLike) -> Path | None:
    """Physics steps/s vs num_envs (log-log): one panel per report section (device or GPU
    host), one line per engine variant, all panels on one shared y scale.

    One panel each keeps a legend readable however many runs docs/benchmarks/ collects (a
    single axes with fifty lines repeats its colours and outgrows any legend), and the shared
    scale keeps panels comparable: a GPU panel sits an order of magnitude above its host's C
    MuJoCo panel."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels: list[tuple[str, dict[str, list[tuple[int, float]]]]] = []
    for device, recs in by_device(records).items():
        series: dict[str, list[tuple[int, float]]] = defaultdict(list)
        for r in recs:
            if r.get("status") == "ok" and (r.get("physics_steps_per_s") or 0) > 0:
                series[_label(r)].append((int(r["num_envs"]), float(r["physics_steps_per_s"])))
        if series:
            panels.append((_short_device(device), dict(series)))
    if not panels:
        return None
    heights = [max(2.4, 0.15 * len(series) + 0.8) for _, series in panels]
    fig, axes = plt.subplots(
        len(panels),
        1,
        figsize=(13, sum(heights) + 0.6),
        sharex=True,
        sharey=True,
        squeeze=False,
        gridspec_kw={"height_ratios": heights},
    )
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    styles = ["-", "--", ":", "-."]
    for ax, (title, series) in zip(axes[:, 0], panels, strict=True):
        for i, (label, pts) in enumerate(sorted(series.items())):
            xs, ys = zip(*sorted(pts), strict=True)
            marker = "*" if label.startswith("Brax PPO") else "o"
            ax.plot(
                xs,
                ys,
                styles[(i // len(colours)) % len(styles)],
                color=colours[i % len(colours)],
                marker=marker,
                ms=5 if marker == "o" else 9,
                label=label,
            )
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_ylabel("physics steps / s")
        ax.set_title(title, fontsize=9, loc="left")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    axes[-1, 0].set_xlabel("parallel envs (num_envs)")
    fig.suptitle("Scorpion (45 dof, 20 loop closures): physics throughput")
    return save_figure(fig, path, dpi=100)


def _short_device(device: str) -> str:
    return device.replace("(R)", "").replace("  ", " ").strip()


# ----------------------------------------------------------------------------------------
# the docs page
# ----------------------------------------------------------------------------------------
ENGINE_NOTES = (
    (
        "MJX env step",
        "the real env step, `jax.vmap(env.step)` inside `jax.lax.scan` over control steps "
        "(physics + observation, reward, invalid-state resets), jit-compiled",
    ),
    ("MJX raw physics", "`jax.vmap` of the env's substep scan of `mjx.step`, no env logic"),
    (
        "C MuJoCo rollout",
        "`mujoco.rollout` of the whole batch per control step (the env's C backend), on all "
        "cores and on one",
    ),
    (
        "env step on C MuJoCo",
        "the real env step on the C backend: one `jax.pure_callback` per control step (what "
        "CPU training uses)",
    ),
    (
        "PyBullet",
        "`models/urdf/scorpion.urdf` with its `<loop_joint>`s closed by point-to-point "
        "constraints, `p.DIRECT`, one env per process (PyBullet has no batched stepping; "
        "several envs = several processes)",
    ),
    ("MuJoCo Warp", "the env / raw physics on MJX's Warp implementation (fast on CUDA GPUs)"),
    (
        "Brax PPO training",
        "the whole PPO loop (`scorpion_mjx.training.runner.run_training`): env steps/s over "
        "the training epochs, compile and evaluation excluded",
    ),
)

INTRO = """\
# Benchmarks

Rollout throughput of the scorpion (`models/mjcf/scene.xml`: 45 dof, 20 equality `connect` loop
closures, floor-only contacts; timestep 1/150 s, i.e. 15 physics substeps per 0.1 s control
step, since the second session: each device section says the substeps its records ran at;
since the sixth session its welded links are fused at compile time and the Newton solver
runs 4 line-search iterations instead of 8, with the robot's acceptance figures unchanged:
records of other models or settings name them in their label)
on every engine the project can run, from the same random starts (`env.reset`) under the same
seeded action stream (policy actions in [-1, 1]^3 held for each control step and mapped to
actuator controls by `task.action_to_controls`).

*Generated by `python -m scorpion_mjx.bench.report` from the JSON files in
[`docs/benchmarks/`](benchmarks/); do not edit by hand. Measure with
`python -m scorpion_mjx.bench --out docs/benchmarks/<name>.json` (`--help` lists the options).*

{engine_table}

Columns: *env steps/s* = control steps (0.1 s) per second summed over the batch; *physics
steps/s* = env steps/s x substeps; *compile s* = `jit(...).lower().compile()` (JAX engines;
Brax PPO: all JAX compilation in the run), apart from run time; *peak mem* = the accelerator's
`peak_bytes_in_use` on GPUs, the process's max RSS on CPUs; *NaN* = envs whose final state is
not finite (the env replaces invalid states by fresh starts, so NaN never leaves it; its
resets are in the JSON as `invalid_count`); *ctrl steps* = control steps timed per env.

Each (engine, num_envs) case runs in its own process with a timeout; JAX engines are compiled
ahead of time, warmed up once, then timed over repeated calls for at least 2 s. Sizes run
smallest first; an engine stops at its first out-of-memory or error (recorded) and skips sizes
predicted to run past the timeout.

Reproduce (CPU, about 20 minutes on 2 cores, MJX compiles 40-80 s per batch size):

```
python -m scorpion_mjx.bench --engines mjx,mjx-raw,mujoco,mujoco-env,pybullet,warp \\
    --engine-num-envs mjx-raw=1,32,256 --ppo --out docs/benchmarks/cpu-<date>.json
python -m scorpion_mjx.bench.report        # this page and the plot
```

GPU (one H100, under 10 minutes; what does not fit in `--time-budget` is recorded as skipped):

```
python -m scorpion_mjx.bench --engines mjx,ppo,mjx-raw,mujoco,warp \\
    --num-envs 1024,4096,16384,65536,131072 --engine-num-envs mujoco=16,256,4096,16384 \\
    --threads all --time-budget 540 --case-timeout 240 --out docs/benchmarks/h100-<date>.json
python -m scorpion_mjx.bench --engines ppo --ppo-backend warp --ppo-num-envs 8192 \
    --case-timeout 240 --out docs/benchmarks/h100-<date>-ppo-warp.json   # PPO on MuJoCo Warp
```

MuJoCo Warp compiles its kernels on first use (over a minute on a fresh machine, cached in
`~/.cache/warp` after): keep `--case-timeout` above that for the first Warp case.

Simulation variants (`--env-config ls_iterations=8`, `solver_iterations=2`,
`integrator=euler`, `jacobian=sparse`; `--model other/scene.xml`) are stored in each record
and named in its label, so a run per variant compares in one table. How a step is called,
not what it simulates: `substep_unroll=15` (the substep scan unrolled) and, on MuJoCo Warp,
`substep_fusion=N` (N Warp steps per MJX call; the default is all 15, `substep_fusion=1` is
MJX's own step; Warp-only keys are left out of the other engines' cases of the same run).
A Warp case never counts its first call, which loads Warp's modules and captures the CUDA
graph; an XLA case is compiled ahead, so a first call longer than `--min-time` is its
measurement.
"""


VERSION_KEYS = ("jax", "jaxlib", "mujoco", "mujoco-mjx", "brax", "pybullet", "warp-lang", "python")
#: Packages whose version decides what a case simulates or how fast: where a device's records
#: differ in one, each record's label names its version, so two releases never share a row.
LABELLED_VERSION_KEYS = ("jax", "mujoco", "mujoco-mjx", "warp-lang")


def _distinct_versions(recs: list[dict[str, Any]], key: str) -> list[str]:
    return sorted({str(v) for r in recs if (v := (r.get("versions") or {}).get(key))})


def _versions(recs: list[dict[str, Any]]) -> str:
    """Every version of each package among a device's records ("mujoco 4.0.1 / 4.1.0")."""
    out = []
    for k in VERSION_KEYS:
        found = _distinct_versions(recs, k)
        if found:
            out.append(f"{k} {' / '.join(found)}")
    return ", ".join(out)


def label_versions(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Copies of the records whose labels name the versions that differ within a device.

    A package update between two runs on one machine (mujoco 4.0.1 -> 4.1.0, say) would
    otherwise merge the two releases' figures under one label in the tables and the plot.
    """
    out = [r for r in records if r.get("num_envs", 0) <= 0]  # "engine unavailable" notes
    for recs in by_device(records).values():
        varying = [k for k in LABELLED_VERSION_KEYS if len(_distinct_versions(recs, k)) > 1]
        if "mujoco" in varying and "mujoco-mjx" in varying:
            varying.remove("mujoco-mjx")  # released together; one of them names the pair
        for r in recs:
            vs = r.get("versions") or {}
            tags = [f"{k} {vs[k]}" for k in varying if vs.get(k)]
            if tags:
                base = r.get("label") or r.get("engine", "?")
                r = dict(r, label=f"{base} [{', '.join(tags)}]")
            out.append(r)
    return out


def summary_rows(recs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The best physics steps/s of each engine variant on a device."""
    best: dict[str, dict[str, Any]] = {}
    for r in recs:
        if r.get("status") != "ok":
            continue
        k = _label(r)
        if k not in best or r["physics_steps_per_s"] > best[k]["physics_steps_per_s"]:
            best[k] = r
    return sorted(best.values(), key=lambda r: -r["physics_steps_per_s"])


STAGES_INTRO = """\
## Where an MJX step spends its time

`python -m scorpion_mjx.bench.stages --num-envs N --out docs/benchmarks/stages/<name>.json`
times each stage of `mjx.step` (JAX implementation) alone on a batch of walking scorpions:
milliseconds per batched physics step, and the stage's share of the stages' sum. Stages are
timed apart, so their sum differs from the full step (XLA fuses and schedules across stage
boundaries in the full step); the shares say where the time goes.
"""


WARP_STAGES_INTRO = """\
## Where a MuJoCo Warp step spends its time

`python -m scorpion_mjx.bench.stages --impl warp --num-envs N --out docs/benchmarks/stages/<f>.json`
(CUDA GPUs) reads the CUDA events MuJoCo Warp records around its own pipeline functions, in
one captured step of a batch of walking scorpions: milliseconds per batched physics step
(nested scopes indented, their time part of their parent's) and the share of the traced step.
The full step is timed apart, without events.
"""


def render_markdown(
    records: list[dict[str, Any]],
    plot_rel: str | None = "images/bench_steps_per_s.png",
    stage_records: list[dict[str, Any]] | None = None,
) -> str:
    engine_table = "\n".join(
        ["| engine | what is timed |", "|---|---|"] + [f"| {a} | {b} |" for a, b in ENGINE_NOTES]
    )
    parts = [INTRO.replace("{engine_table}", engine_table)]
    if plot_rel:
        parts.append(f"![physics steps/s vs num_envs]({plot_rel})\n")
    groups = by_device(records)
    for device, recs in groups.items():
        dates = sorted({str(r.get("timestamp", ""))[:10] for r in recs})
        hosts = sorted({str(r.get("host", "")) for r in recs})
        cpu = recs[0].get("cpu_model")
        ncpu = recs[0].get("cpu_count")
        # A GPU kind is lent on more than one host; name every host CPU its records ran beside.
        details = " / ".join(sorted({str(r["cpu_detail"]) for r in recs if r.get("cpu_detail")}))
        parts.append(f"## {device}\n")
        facts = [
            f"- measured {', '.join(dates)} on host {', '.join(hosts)}"
            + (f" (host CPU: {cpu}, {ncpu} cores" if cpu else "")
            + (f"; {details})" if details else ")" if cpu else ""),
            f"- versions: {_versions(recs)}",
            f"- files: {', '.join(sorted({str(r.get('source', '?')) for r in recs}))}",
        ]
        subs = sorted({int(r["substeps"]) for r in recs if r.get("substeps")})
        if subs:
            facts.append(
                f"- physics substeps per 0.1 s env step: {', '.join(map(str, subs))} "
                "(physics steps/s = env steps/s x substeps)"
            )
        for note in sorted({r["note"] for r in recs if r.get("note")}):
            facts.append(f"- note: {note}")
        loads = [r["loadavg_1m"] for r in recs if isinstance(r.get("loadavg_1m"), int | float)]
        if loads:
            facts.append(
                f"- 1-minute load average at the cases' starts: {min(loads):.1f} to "
                f"{max(loads):.1f} (on {recs[0].get('cpu_count', '?')} cores)"
            )
        nproc = {r.get("nproc_env") for r in recs} - {None}
        if nproc:
            facts.append(f"- `NPROC={','.join(sorted(nproc))}` (see DESIGN.md, toolchain facts)")
        parts.append("\n".join(facts) + "\n")
        best = summary_rows(recs)
        if best:
            parts.append("Best of each engine:\n")
            lines = ["| engine | num_envs | physics steps/s | env steps/s |", "|---|---|---|---|"]
            for r in best:
                lines.append(
                    f"| {_label(r)} | {r['num_envs']:,} | {_rate(r['physics_steps_per_s'])} | "
                    f"{_rate(r['env_steps_per_s'])} |"
                )
            parts.append("\n".join(lines) + "\n")
        parts.append("All cases:\n")
        parts.append(markdown_table(recs) + "\n")
        notes = sorted(
            {
                f"{_label(r)} at {r['num_envs']:,}: {r['status']} - {r.get('message', '')}"
                for r in recs
                if r.get("status") != "ok" and r.get("message")
            }
        )
        if notes:
            parts.append("Notes:\n\n" + "\n".join(f"- {n}" for n in notes) + "\n")
    unavailable = sorted(
        {
            f"{r.get('engine')} ({r.get('device', '?')}): {r.get('message')}"
            for r in records
            if r.get("num_envs", 0) <= 0
        }
    )
    if unavailable:
        parts.append("## Not measured\n\n" + "\n".join(f"- {u}" for u in unavailable) + "\n")
    jax_stages = [r for r in stage_records or [] if r.get("engine") != "warp-stages"]
    warp_stages = [r for r in stage_records or [] if r.get("engine") == "warp-stages"]
    if jax_stages:
        from scorpion_mjx.bench import stages

        parts.append(STAGES_INTRO)
        parts.append(stages.markdown(jax_stages) + "\n")
    if warp_stages:
        from scorpion_mjx.bench import warp_stages as ws

        parts.append(WARP_STAGES_INTRO)
        parts.append(ws.markdown(warp_stages) + "\n")
    return "\n".join(parts).rstrip() + "\n"


def render_docs(
    paths: Iterable[str | os.PathLike],
    docs_path: str | os.PathLike = DOCS_PAGE,
    plot_path: str | os.PathLike = PLOT_PATH,
    stages_glob: str = STAGES_GLOB,
) -> tuple[Path, Path | None]:
    records = label_versions(load(paths))
    stage_records = [json.loads(Path(p).read_text()) for p in sorted(glob.glob(stages_glob))]
    docs_path, plot_path = Path(docs_path), Path(plot_path)
    png = plot(records, plot_path)
    rel = os.path.relpath(plot_path, docs_path.parent) if png else None
    docs_path.parent.mkdir(parents=True, exist_ok=True)
    docs_path.write_text(render_markdown(records, rel, stage_records))
    return docs_path, png


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m scorpion_mjx.bench.report", description=__doc__.split("\n\n")[0]
    )
    ap.add_argument(
        "files", nargs="*", help="benchmark JSON files (default docs/benchmarks/*.json)"
    )
    ap.add_argument("--docs", type=Path, default=DOCS_PAGE, help="markdown page to write")
    ap.add_argument("--plot", type=Path, default=PLOT_PATH, help="PNG to write")
    ap.add_argument(
        "--render-docs", action="store_true", help="write the page and plot (the default)"
    )
    ap.add_argument("--check", action="store_true", help="only validate the files")
    ap.add_argument("--table", action="store_true", help="print the tables too")
    args = ap.parse_args(argv)
    files = args.files or sorted(glob.glob(RESULTS_GLOB))
    if not files:
        print(f"no benchmark JSON files (looked for {RESULTS_GLOB})", file=sys.stderr)
        return 2
    records = load(files)
    bad = 0
    for i, rec in enumerate(records):
        for err in validate_record(rec):
            bad += 1
            print(f"{rec.get('source')}[{i}]: {err}", file=sys.stderr)
    if args.check:
        print(f"{len(records)} records in {len(files)} files, {bad} problems")
        return 1 if bad else 0
    if args.table:
        print(format_table(label_versions(records)))
    docs, png = render_docs(files, args.docs, args.plot)
    print(f"wrote {docs}" + (f" and {png}" if png else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
