"""Benchmark records -> printed tables, ``docs/benchmarks.md`` and a log-log plot.

``python -m scorpion_mjx.bench.report [FILE.json ...]`` (default: ``docs/benchmarks/*.json``)
regenerates ``docs/benchmarks.md`` and ``docs/images/bench_steps_per_s.png`` from the committed
JSON files (each a list of records written by ``python -m scorpion_mjx.bench --out``).
``--check`` only validates the files.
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
        if not isinstance(data, list):
            raise ValueError(f"{path}: expected a JSON list of records")
        for rec in data:
            rec = dict(rec)
            rec.setdefault("source", Path(path).name)
            records.append(rec)
    return records


def validate_record(rec: dict[str, Any]) -> list[str]:
    """Problems with one record (empty if it matches the schema)."""
    if rec.get("engine") == "train":  # a training run's time to criterion
        from scorpion_mjx.training.record import validate

        return validate(rec)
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
step, since commit 000493f of 2026-12-14: each device section says the substeps its records
ran at; since commits e8ca8d8 and 2fe8da3 of 2026-12-14 its welded links are fused at compile
time and the Newton solver runs 4 line-search iterations instead of 8, with the robot's
acceptance figures unchanged; since the evening of 2026-12-17 it runs 6 Newton and 6
line-search iterations with stiffer loops (4 / 4 before: every record up to that date ran
4 / 4), for physics that stays valid on rough ground ([physics validity](physics_validity.md)):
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

```bash
python -m scorpion_mjx.bench --engines mjx,mjx-raw,mujoco,mujoco-env,pybullet,warp \\
    --engine-num-envs mjx-raw=1,32,256 --ppo --out docs/benchmarks/cpu-<date>.json
python -m scorpion_mjx.bench.report        # this page and the plot
```

GPU (one H100, under 10 minutes; what does not fit in `--time-budget` is recorded as skipped):

```bash
python -m scorpion_mjx.bench --engines mjx,ppo,mjx-raw,mujoco,warp \\
    --num-envs 1024,4096,16384,65536,131072 --engine-num-envs mujoco=16,256,4096,16384 \\
    --threads all --time-budget 540 --case-timeout 240 --out docs/benchmarks/h100-<date>.json
python -m scorpion_mjx.bench --engines ppo --ppo-backend warp --ppo-num-envs 8192 \\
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


#: What the records say, newest first: the figures each device reached, the command of each,
#: and what was learned. Hand-written (a record holds numbers, not their reading); dated and
#: versioned like the records, so it stays true when newer ones arrive.
FINDINGS = """\
## Findings, by date

Targets for one H100: >= 3M physics steps/s at <= 16,384 envs, >= 150k env steps/s, >= 10x the
same host's C MuJoCo on all its cores, and the Brax PPO loop >= 100k env steps/s. Every figure
below is in the tables further down; `scorpion-bench` is `python -m scorpion_mjx.bench`.

### 2026-12-22, one H100: the committed model keeps 3M physics steps/s

mujoco and mujoco-mjx 4.2.0, JAX 0.11.2, warp-lang 1.20.1; 16-core Xeon host (family 6 model
143); one call (`docs/gpu/physics_fix.sh`, `h100-2026-12-22-*.json`). The model since the
2026-12-17 solver change (6 Newton / 6 line-search iterations, loops stiff from zero violation)
beside the one before it (a24d7b9, 4 / 4), each in its own process:

| engine | envs | physics steps/s | env steps/s | vs C MuJoCo, 16 cores | command |
|---|---|---|---|---|---|
| MuJoCo Warp env step (the default, 15 substeps per call), committed model | 16,384 | **3.18M** | **212k** | **11.1x** | `scorpion-bench --engines warp,mujoco --num-envs 16384 --threads all` |
| the same, a24d7b9 model | 16,384 | 3.17M | 211k | 10.9x | the same with `--model` |
| C MuJoCo `mujoco.rollout`, 16 threads, committed / a24d7b9 model | 16,384 | 286k / 291k | 19k | 1x | the first rows' |

The solver change costs nothing the call can resolve (0.3 %). Against 2026-12-16's 3.52M
(mujoco 4.1.0, a host CPU of family 6 model 207) both models are 10 % slower: the versions and
the host changed, the model did not make the difference. The physics-validity counts of the same
call (0 NaN, 0 bad accelerations, 0 loop gaps >= 1 mm over 1,048,576 randomized env steps on
MuJoCo Warp and on MJX-JAX) are in [physics validity](physics_validity.md).

### 2026-12-16, one H100: every target met

mujoco and mujoco-mjx 4.1.0, JAX 0.11.2, warp-lang 1.20.1; 16-core Xeon host (family 6 model
207); all on one machine within eight minutes (`h100-2026-12-16-*.json`).

| engine | envs | physics steps/s | env steps/s | vs C MuJoCo, 16 cores | command |
|---|---|---|---|---|---|
| MuJoCo Warp env step, 15 substeps per MJX call (the default) | 16,384 | **3.52M** (repeat 3.52M) | **234k** | **12.4x** | `scorpion-bench --engines warp,mujoco --num-envs 16384 --threads all --env-config substep_fusion=15` |
| MuJoCo Warp env step, one MJX call per substep | 16,384 | 3.41M | 228k | 12.1x | `scorpion-bench --engines warp --num-envs 16384 --env-config substep_fusion=1` |
| MuJoCo Warp env step, 15 per call | 4,096 / 8,192 / 32,768 | 2.52M / 3.14M / 3.76M | 168k / 209k / 251k | | `scorpion-bench --engines warp --engine-num-envs warp=4096,8192,32768 --env-config substep_fusion=15` |
| C MuJoCo `mujoco.rollout`, 16 threads (same run as the first row) | 16,384 | 283k | 19k | 1x | the first row's |
| Brax PPO loop on MuJoCo Warp, 15 per call | 8,192 | 2.47M | 164k | | `scorpion-bench --engines ppo --ppo-num-envs 8192 --ppo-backend warp --env-config substep_fusion=15` |

Against the H100 of 2026-12-15 (mujoco-mjx 3.17.0, the same Warp buffers, one call per
substep: 2.84M), one call per substep is now 3.41M (+20 %) and fusion adds 3.1 % on top; both
the versions and the host CPU changed between the two (that host: family 6 model 143, 2.0 GHz,
105 MB cache; this one model 207, 2.1 GHz, 300 MB), and the time around each MJX call is
host-side work, so these runs cannot say which gave the 20 %. The other CPU is also why C
MuJoCo reached 283k here against 186k then, and why the ratio is lower than then (15.2x). Each
timing is short (two timed calls of 20 control steps at 16,384 envs, 2.8 s); the repeat agreed
to 0.03 %. The robot's loops stay closed on this H100's MuJoCo Warp (`scorpion-acceptance
--warp`: largest gap 0.63 mm, finite), and the Warp tests passed there (11 of 11).

### 2026-12-16, one H200: every target met

The same versions; 16-core Xeon host (family 6 model 207); one bench process per row group, all
within ten minutes (`h200-2026-12-16-*.json`).

| engine | envs | physics steps/s | env steps/s | vs C MuJoCo, 16 cores |
|---|---|---|---|---|
| MuJoCo Warp env step, 15 substeps per MJX call (the default) | 16,384 | **3.68M** (repeat 3.68M) | **245k** | **13.6x** |
| MuJoCo Warp env step, one MJX call per substep | 16,384 | 3.58M (repeats 3.58M, 3.59M) | 239k | 13.2x |
| MuJoCo Warp env step, 15 per call | 4,096 / 8,192 / 32,768 | 2.61M / 3.26M / 3.63M | 174k / 217k / 242k | |
| C MuJoCo `mujoco.rollout`, 16 threads | 16,384 | 271k | 18k | 1x |
| Brax PPO loop on MuJoCo Warp, 15 per call | 8,192 | 2.42M | 161k | |

Commands: `scorpion-bench --engines warp --num-envs 16384 --env-config substep_fusion=15` (and
`=1`, alternating, two runs each), `--engine-num-envs warp=4096,8192,32768` for the other sizes,
`scorpion-bench --engines warp,mujoco --num-envs 16384 --threads all --env-config
substep_fusion=15` for C MuJoCo, `scorpion-bench --engines ppo --ppo-num-envs 8192 --ppo-backend
warp --env-config substep_fusion=15`. The C MuJoCo row comes from that run; its Warp case (the
machine's first, kernels compiling) measured 982k because the bench took its 5.0 s first call,
which loads Warp's modules and captures the CUDA graph, as the measurement. The bench now never
times a Warp case's first call (`tests/test_bench.py`); that record is left out of
`docs/benchmarks/` and the file holds the C MuJoCo record alone. The 32,768 case was timed by that same rule before the fix (its
first call took 2.7 s), so 3.63M is a lower bound.

One MJX call per substep measured 3.58M here against 2.92M on the H200 of 2026-12-15
(mujoco-mjx 3.17.0, and larger Warp buffers then: 52 contacts and 273 constraint rows per
world, now 19 and 141); these runs cannot tell the two changes apart. Fusing the 15 substeps
into one call adds 2.7 %, far less than the H100 fit of 2026-12-15 predicted for mujoco-mjx
3.17.0 (3.26M against 2.84M, +15 %): with 4.1.0 little of that per-call cost seems left.
Fused and plain steps agree within MuJoCo Warp's own run-to-run spread on a GPU (its kernels
accumulate with atomics: two plain runs part by 2.1e-6 in qpos after 3 control steps on this
H200, fused ones from them by 1.3e-6 to 2.3e-6; on the CPU they agree to 1e-6).

### 2026-12-15, one H100: 3M physics steps/s missed by 5 %

mujoco 4.0.1, mujoco-mjx 3.17.0, JAX 0.11.2, warp-lang 1.20.1; 16-core Xeon host (family 6
model 143); each row group is one bench run, with C MuJoCo on the same host in the same run
(`h100-2026-12-15-*.json`).

| engine | envs | physics steps/s | env steps/s | vs C MuJoCo, 16 cores |
|---|---|---|---|---|
| MuJoCo Warp env step | 4,096 | 2.02M | 135k | |
| MuJoCo Warp env step | 16,384 | 2.84M | 189k | 15.2x |
| MuJoCo Warp env step | 32,768 | 3.03M | 202k | |
| MuJoCo Warp env step | 65,536 | 3.18M | 212k | |
| MJX env step (JAX) | 16,384 | 754k | 50k | 4.0x |
| C MuJoCo `mujoco.rollout`, 16 threads | 16,384 | 186k | 12k | 1x |
| C MuJoCo `mujoco.rollout`, 16 threads (its best size) | 1,024 | 213k | 14k | |
| C MuJoCo `mujoco.rollout`, 1 thread | 1,024 | 17k | 1.1k | |
| Brax PPO loop on MuJoCo Warp | 8,192 | 2.28M | 152k | |
| Brax PPO loop on MJX (JAX) | 8,192 | 677k | 45k | |

Commands: `scorpion-bench --engines warp,mujoco,mjx --num-envs 16384 --engine-num-envs
warp=4096,16384,32768,65536 --threads all`, `scorpion-bench --engines mujoco --num-envs 1024
--threads 1,all`, `scorpion-bench --engines ppo --ppo-num-envs 8192 --ppo-backend warp` (and
`mjx`). 150k env steps/s (189k), 10x the host's C MuJoCo (15.2x at the same size, 13.3x
against C MuJoCo's best size) and PPO 100k env steps/s (152k) were met; 3M physics steps/s at
<= 16,384 envs was not: 2.84M (3.03M needed 32,768). Two more runs of the 16,384 case gave
2.85M and 2.84M.

Where the rest went (`scorpion-bench-stages --impl warp --num-envs 16384`): MuJoCo Warp's own
captured step takes 4.98 ms for the 16,384 worlds, **3.29M physics steps/s**: the solver 40 %,
position stage 26 % (constraint build 11 %, kinematics 9 %), the implicit integrator 14 %,
`fwd_acceleration` 12 %. The same step called through MJX costs 5.69 ms (2.88M, physics only,
`--engines warp-raw`; the env's observation, reward and resets cost 1 % more), and the Warp env
step's time per physics step fits 0.81 ms + 0.30 us x num_envs from 4,096 to 65,536 envs:
about 0.8 ms per step that does not grow with the batch, while Warp's own graph has next to no
such term (4.98 ms at 16,384 = 0.30 us x 16,384). That points at time around each MJX call
(host-side work while the device waits), not at GPU work. Two switches go at it:
`substep_fusion=n` (`--env-config`, a divisor of the 15 substeps) runs n MuJoCo Warp steps
inside one MJX call and one captured CUDA graph (`scorpion_mjx/envs/warp_substeps.py`, built
from MJX's own generated binding), so a control step pays the per-call cost once instead of 15
times; it became the default on MuJoCo Warp once timed (above). `substep_unroll=15` unrolls the
substep scan, which helps if the wait is XLA's loop reading its condition back to the host at
every iteration; it is still untimed on a GPU.

What did not help on Warp (this H100, 16,384 envs): 3 line-search iterations (2.85M; the model
keeps 4), solver `tolerance` 1e-5 or 1e-4 (2.85M both, and Warp's own step the same 5.0 ms:
the solver's early exit does not shorten the batch's step here), and even 3 Newton iterations,
which fail the loop-gap check, only reach 2.93M.

### 2026-12-15, one H200: MuJoCo Warp 2.92M at 16,384 envs

mujoco 4.0.1, mujoco-mjx 3.17.0, JAX 0.11.2, warp-lang 1.20.1, larger Warp buffers than now (52
contacts and 273 rows per world); 16-core host (`h200-2026-12-15-*.json`). `scorpion-bench
--engines warp,mjx,mujoco --num-envs 4096,16384,65536 --engine-num-envs mujoco=16384
--engine-num-envs mjx=16384 --threads all,1`: Warp 2.92M physics steps/s
at 16,384 (195k env steps/s, 15.8x the host's C MuJoCo at 185k), 3.20M at 65,536; MJX-JAX 821k
(4.4x). `scorpion-bench --engines ppo --ppo-num-envs 8192 --ppo-backend warp`: 157k env
steps/s. `XLA_FLAGS=--xla_gpu_triton_gemm_any=true` changed nothing for MJX (819k);
`ls_iterations=8` and `jacobian=sparse` ran at the same speed on Warp (2.92M) and
`jacobian=dense` at 2.14M.

### 2026-12-15, the 2-core CPU VM: fused Warp substeps

mujoco 4.0.1, mujoco-mjx 3.17.0, warp-lang 1.20.1, MuJoCo Warp running its kernels on the CPU
(`cpu-2026-12-15-warp-*.json`): `scorpion-bench --engines warp --num-envs 2 --min-time 5
--control-steps 4`, alternating with `--env-config substep_fusion=15`: one call per substep 226
and 227 physics steps/s at 2 envs, fused 354 and 383; at 16 envs (`--num-envs 16
--control-steps 2`) 1,457 against 1,733. A CPU
figure only; the GPU ones are above.

### 2026-12-14, the 2-core CPU VM: the model's solver settings

mujoco 4.0.1, mujoco-mjx 3.17.0, JAX 0.10.2 (`cpu-2026-12-14-variants.json`). The stage profile
(`scorpion-bench-stages --num-envs 32`) shows the constraint solver taking 66-69 % of an
`mjx.step`, the rest spread over a dozen stages of 2-8 % each. What passes the robot's
acceptance figures went into the model ([robot](robot.md)): 4 line-search iterations instead
of 8 and the welded tail and palp links fused (tree depth 7 -> 3). MJX env step at 32 envs,
physics steps/s (`scorpion-bench --engines mjx --num-envs 32`, with `--model` on the old
models and `--env-config` for the variants): 2.6k before, 2.7k fused, 3.3k fused with
`ls_iterations=4`, 3.6k on the committed model (+37 %; runs a few minutes apart vary by about
10 %); `jacobian=sparse` 2.7k, so the model keeps `auto` (dense at 45 dof). On 2026-12-15, 3
line-search iterations were not measurably faster (two runs each, 3.8k / 3.4k with 4, 2.8k /
3.8k with 3). On mujoco 4.1.0 (2026-12-16, `cpu-2026-12-16-mujoco41*.json`, `scorpion-bench
--engines mjx,mujoco,mujoco-env,pybullet --num-envs 1,32,128 --ppo`): MJX 3.0k at 32 envs
(3.3k in a second run), within the VM's spread of the 3.6k on 4.0.1.

### 2026-12-14, one H200: the first GPU figures

mujoco 4.0.1, mujoco-mjx 3.17.0, JAX 0.11.2, the model before e8ca8d8 (unfused, 8 line-search
iterations) (`h200-2026-12-14.json`): MJX env step 652k / 751k / 807k physics steps/s at
4,096 / 16,384 / 65,536 envs against C MuJoCo on the host's 16 cores at 250k (4,096) and 243k
(16,384): 3.1x. Brax PPO on MJX-JAX in a training run on that H200: 45.5k env steps/s.
"""  # noqa: E501 (markdown table rows)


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


TRAIN_INTRO = """\
## Time to the paper's criterion (training runs)

Wall time from the training process's start (interpreter start-up, imports, compile included)
to the first checkpoint that converges in >= 24 of 25 random starts on the sweep's selection
seed (C MuJoCo replay, 1000 steps, 5 cm margin), and the same checkpoint's converged runs on two
unseen report seeds. *cache*: whether the JAX and MuJoCo Warp compilation caches were empty
(cold) or held this configuration's programs (warm). Records: `python -m
scorpion_mjx.training.record RUN_DIR... --cache cold|warm --out docs/benchmarks/<file>.json`
after `python -m scorpion_mjx.evaluation.sweep RUN_DIR`.
"""


def _not_met(rec: dict[str, Any]) -> str:
    trained = rec.get("env_steps_trained")
    text = f"not met by {trained:,} env steps" if isinstance(trained, int) else "not met"
    return text + (" (run cut)" if rec.get("cut") else "")


def train_table(records: list[dict[str, Any]]) -> str:
    """Markdown rows of train records, oldest first."""
    head = (
        "| date | device | preset | impl | seed | cache | time to criterion | compile s | "
        "env steps | unseen seeds | file |"
    )
    lines = [head, "|" + "---|" * 11]
    for r in sorted(records, key=lambda r: (str(r.get("timestamp")), r.get("seed") or 0)):
        t = r.get("time_to_criterion_s")
        unseen = r.get("converged_unseen") or []
        lines.append(
            f"| {str(r.get('timestamp', ''))[:10]} | {r.get('device')} | {r.get('preset')} | "
            f"{r.get('impl')} | {r.get('seed')} | {r.get('cache')} | "
            + (f"{t:.0f} s" if isinstance(t, int | float) else _not_met(r))
            + f" | {_secs(r.get('compile_s'))} | "
            + (f"{r['env_steps']:,}" if r.get("env_steps") else "-")
            + f" | {' + '.join(f'{c}/25' for c in unseen)} | {r.get('source', '?')} |"
        )
    return "\n".join(lines)


def render_markdown(
    records: list[dict[str, Any]],
    plot_rel: str | None = "images/bench_steps_per_s.png",
    stage_records: list[dict[str, Any]] | None = None,
    train_records: list[dict[str, Any]] | None = None,
) -> str:
    engine_table = "\n".join(
        ["| engine | what is timed |", "|---|---|"] + [f"| {a} | {b} |" for a, b in ENGINE_NOTES]
    )
    parts = [INTRO.replace("{engine_table}", engine_table)]
    if plot_rel:
        parts.append(f"![physics steps/s vs num_envs]({plot_rel})\n")
    parts.append(FINDINGS)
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
    if train_records:
        parts.append(TRAIN_INTRO)
        parts.append(train_table(train_records) + "\n")
    return "\n".join(parts).rstrip() + "\n"


def render_docs(
    paths: Iterable[str | os.PathLike],
    docs_path: str | os.PathLike = DOCS_PAGE,
    plot_path: str | os.PathLike = PLOT_PATH,
    stages_glob: str = STAGES_GLOB,
) -> tuple[Path, Path | None]:
    loaded = load(paths)
    train_records = [r for r in loaded if r.get("engine") == "train"]
    records = label_versions([r for r in loaded if r.get("engine") != "train"])
    stage_records = [json.loads(Path(p).read_text()) for p in sorted(glob.glob(stages_glob))]
    docs_path, plot_path = Path(docs_path), Path(plot_path)
    png = plot(records, plot_path)
    rel = os.path.relpath(plot_path, docs_path.parent) if png else None
    docs_path.parent.mkdir(parents=True, exist_ok=True)
    docs_path.write_text(render_markdown(records, rel, stage_records, train_records))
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
    ap.add_argument("--check", action="store_true", help="only validate the files")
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
    docs, png = render_docs(files, args.docs, args.plot)
    print(f"wrote {docs}" + (f" and {png}" if png else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
