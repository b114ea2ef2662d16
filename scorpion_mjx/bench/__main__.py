"""``python -m scorpion_mjx.bench`` (console script ``scorpion-bench``): rollout benchmark.

Measures env (control) steps/s and physics steps/s of the scorpion on every engine over a
sweep of batch sizes, compile time apart from run time, peak memory and NaN counts; prints a
table and writes JSON (``--out``). ``python -m scorpion_mjx.bench.report`` turns committed
JSON files into ``docs/benchmarks.md`` and a plot.

Every (engine, num_envs) case runs in its own subprocess (``--worker``), so that a hang is
killed at ``--case-timeout``, an out-of-memory failure cannot poison later cases, and peak
memory is per case. Sizes run smallest first; an engine stops at its first failure (OOM,
error, timeout) and skips its larger sizes once one case ran (compile excluded) longer than
``--slow-s`` or would (predicted from the previous size's rate) exceed the timeout.
``--time-budget`` bounds the whole run; results are written to ``--out`` after every case, so
a killed run keeps them.

Examples::

    python -m scorpion_mjx.bench --quick
    python -m scorpion_mjx.bench --engines mjx,mujoco --num-envs 1,8,32 --out cpu.json
    python -m scorpion_mjx.bench --engines mjx,mjx-raw,mujoco --ppo --out $OUT/h100.json
"""

from __future__ import annotations

import os
import sys
from pathlib import Path


def _gpu_visible() -> bool:
    return any(Path(p).exists() for p in ("/dev/nvidiactl", "/dev/nvidia0", "/dev/kfd"))


# JAX 0.10 on a small CPU deadlocks in batched LAPACK unless NPROC=1 is set before JAX starts
# (DESIGN.md, toolchain facts). Only for CPU hosts: on a GPU host it would shrink XLA's
# host thread pool for no reason. Children inherit it.
if not _gpu_visible():
    os.environ.setdefault("NPROC", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import queue  # noqa: E402
import shutil  # noqa: E402
import signal  # noqa: E402
import subprocess  # noqa: E402
import tempfile  # noqa: E402
import threading  # noqa: E402
import time  # noqa: E402
from datetime import UTC, datetime  # noqa: E402
from typing import Any  # noqa: E402

from scorpion_mjx.bench import common  # noqa: E402
from scorpion_mjx.bench import engines as E  # noqa: E402
from scorpion_mjx.bench.options import add_simulation_arguments, parse_env_config  # noqa: E402

DEFAULT_SIZES = {
    "cpu": {
        "default": [1, 8, 32, 128, 256],
        "mujoco": [1, 8, 32, 128, 256, 1024, 4096],
        "ppo": [64],
    },
    "gpu": {
        "default": [1024, 4096, 16384, 32768, 65536, 131072],
        "mujoco": [1, 16, 256, 1024, 4096, 16384],
        "ppo": [8192],
    },
}
DEFAULT_ENGINES = ["mjx", "mjx-raw", "mujoco", "mujoco-env", "pybullet", "warp", "warp-raw"]
#: A worker prints its record on one stdout line after this marker.
RESULT_PREFIX = "@@BENCH_RECORD@@ "


def _ints(text: str) -> list[int]:
    try:
        vals = [int(v) for v in text.split(",") if v.strip()]
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers: {text!r}") from exc
    if not vals or any(v <= 0 for v in vals):
        raise argparse.ArgumentTypeError(f"expected positive integers: {text!r}")
    return vals


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="scorpion-bench",
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=(
            "engines: "
            + ", ".join(E.ENGINES)
            + " (ppo: with --ppo)\nrecords: "
            + ", ".join(common.REQUIRED_FIELDS)
        ),
    )
    ap.add_argument(
        "--engines",
        default=None,
        help=f"comma-separated engines (default: {','.join(DEFAULT_ENGINES)})",
    )
    ap.add_argument(
        "--num-envs",
        type=_ints,
        default=None,
        help="batch sizes for every engine (default: per platform, e.g. CPU 1,8,32,128,256; "
        "GPU 1024..131072; PyBullet always runs 1 and one env per core)",
    )
    ap.add_argument(
        "--engine-num-envs",
        action="append",
        default=[],
        metavar="ENGINE=LIST",
        help="batch sizes for one engine, e.g. mujoco=1,64,1024 (repeatable)",
    )
    ap.add_argument(
        "--control-steps",
        type=int,
        default=None,
        help="control steps (0.1 s each, 15 physics steps) per timed call (default 20); fewer "
        "at large batches, so that a call takes about --target-call-s (10 s)",
    )
    ap.add_argument(
        "--target-call-s",
        type=float,
        default=10.0,
        help="aim a timed call at this many seconds, predicted from the previous size's rate",
    )
    ap.add_argument(
        "--min-time",
        type=float,
        default=None,
        help="time each case for at least this long after the warm-up call (default 2 s)",
    )
    ap.add_argument(
        "--threads",
        default="all,1",
        help="C MuJoCo thread counts: 'all' = os.cpu_count() (default all,1)",
    )
    ap.add_argument("--ppo", action="store_true", help="also time the Brax PPO training loop")
    ap.add_argument("--ppo-num-envs", type=_ints, default=None, help="PPO num_envs (list)")
    ap.add_argument(
        "--ppo-backend",
        choices=("mjx", "mujoco", "warp"),
        default=None,
        help="env backend for PPO: mjx, mujoco (C MuJoCo) or warp (mjx on MuJoCo Warp); "
        "default mjx on GPU, mujoco on CPU",
    )
    ap.add_argument(
        "--ppo-updates", type=int, default=4, help="PPO updates to time (default 4, >= 2)"
    )
    ap.add_argument("--out", type=Path, default=None, help="write the records to this JSON file")
    ap.add_argument(
        "--quick", action="store_true", help="tiny run (batch 2, 2 control steps; for tests)"
    )
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--note", default=None, help="free text stored in every record (e.g. the conditions)"
    )
    add_simulation_arguments(ap)
    ap.add_argument(
        "--platform",
        choices=("auto", "cpu", "gpu"),
        default="auto",
        help="which defaults to use (auto: ask JAX)",
    )
    ap.add_argument(
        "--case-timeout",
        type=float,
        default=300.0,
        help="kill a case after this many seconds (default 300)",
    )
    ap.add_argument(
        "--slow-s",
        type=float,
        default=120.0,
        help="after a case runs longer than this (compile excluded), skip the engine's larger "
        "sizes (default 120)",
    )
    ap.add_argument(
        "--time-budget",
        type=float,
        default=None,
        help="stop starting cases after this many seconds in all (default: none)",
    )
    ap.add_argument(
        "--in-process", action="store_true", help="run cases in this process (no timeouts)"
    )
    ap.add_argument("--worker", default=None, help=argparse.SUPPRESS)
    return ap


# ----------------------------------------------------------------------------------------
# subprocess plumbing
# ----------------------------------------------------------------------------------------
def probe_platform(timeout: float = 180.0) -> tuple[str, str]:
    """(platform 'cpu'|'gpu', device description) from JAX in a throwaway process, described
    by the cases' own :func:`common.jax_device` so that parent and cases name it alike."""
    code = (
        "from scorpion_mjx.bench.common import jax_device; d, p = jax_device(); "
        "print('@@', p, '|', d)"
    )
    try:
        out = subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            timeout=timeout,
            env=dict(os.environ),
        ).stdout
    except (subprocess.TimeoutExpired, OSError):
        return "cpu", common.cpu_device()
    for line in out.splitlines():
        if line.startswith("@@"):
            plat, device = (s.strip() for s in line[2:].split("|", 1))
            return ("cpu" if plat == "cpu" else "gpu"), device
    return "cpu", common.cpu_device()


def child_env(engine: str, platform: str) -> dict[str, str]:
    env = dict(os.environ)
    if engine in ("mujoco", "pybullet") or (engine == "mujoco-env" and platform == "gpu"):
        env["JAX_PLATFORMS"] = "cpu"  # JAX only builds start states / control tables here
        env.setdefault("NPROC", "1")
    elif platform == "cpu":
        env.setdefault("NPROC", "1")
    else:
        # Let a sweep find the largest batch that fits: most of the card for JAX's pool.
        env.setdefault("XLA_PYTHON_CLIENT_MEM_FRACTION", "0.95")
        if engine.startswith("warp"):
            env.setdefault("XLA_PYTHON_CLIENT_PREALLOCATE", "false")
    env.setdefault("PYTHONUNBUFFERED", "1")
    return env


_CHILDREN: set[subprocess.Popen] = set()


def _kill_group(proc: subprocess.Popen) -> None:
    """SIGKILL a case's process group (the case and anything it spawned; nothing else)."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def _on_signal(signum: int, frame: Any) -> None:
    for proc in list(_CHILDREN):
        _kill_group(proc)
    print(f"\nscorpion-bench: signal {signum}: killed the running case; exiting", flush=True)
    raise SystemExit(128 + signum)


def install_signal_handlers() -> None:
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        try:
            signal.signal(sig, _on_signal)
        except (ValueError, OSError):  # not the main thread / unsupported
            pass


def _watch_parent() -> None:
    """In a case: exit if the sweep that started it dies (even by SIGKILL), so that no
    orphaned case keeps holding a GPU."""
    parent = os.getppid()

    def loop() -> None:
        while True:
            time.sleep(2.0)
            if os.getppid() != parent:
                os._exit(3)

    threading.Thread(target=loop, daemon=True).start()


def run_subprocess(case: dict[str, Any], timeout: float, platform: str) -> tuple[dict, float]:
    cmd = [sys.executable, "-m", "scorpion_mjx.bench", "--worker", json.dumps(case)]
    t0 = time.monotonic()
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        bufsize=1,
        env=child_env(case["engine"], platform),
        start_new_session=True,
    )
    _CHILDREN.add(proc)
    try:
        return _follow(proc, case, timeout, t0)
    finally:
        _CHILDREN.discard(proc)


def _follow(
    proc: subprocess.Popen, case: dict[str, Any], timeout: float, t0: float
) -> tuple[dict, float]:
    lines: queue.Queue = queue.Queue()

    def reader() -> None:
        assert proc.stdout is not None
        for line in proc.stdout:
            lines.put(line.rstrip("\n"))
        lines.put(None)

    th = threading.Thread(target=reader, daemon=True)
    th.start()
    record, tail, timed_out = None, [], False
    deadline = t0 + timeout
    done = False
    while not done:
        try:
            line = lines.get(timeout=max(min(deadline - time.monotonic(), 5.0), 0.05))
        except queue.Empty:
            if time.monotonic() > deadline:
                timed_out = True
                _kill_group(proc)
                break
            continue
        if line is None:
            done = True
        elif line.startswith(RESULT_PREFIX):
            record = json.loads(line[len(RESULT_PREFIX) :])
        else:  # MJX's absent-Warp notices are dropped at the source (scorpion_mjx.quiet_mjx)
            tail = (tail + [line])[-20:]
            print("    " + line, flush=True)
    try:
        proc.wait(timeout=30)
    except subprocess.TimeoutExpired:
        _kill_group(proc)
        proc.wait()
    wall = time.monotonic() - t0
    if record is None:
        status = "timeout" if timed_out else ("oom" if proc.returncode == -9 else "error")
        msg = (
            f"killed after {timeout:.0f}s (--case-timeout, or what --time-budget had left)"
            if timed_out
            else f"worker exited with code {proc.returncode}: " + " / ".join(tail[-3:])
        )
        if proc.returncode == -9 and not timed_out:
            msg += " (SIGKILL: probably out of host memory)"
        record = common.base_record(case["engine"], case["engine"], case["num_envs"])
        record.update(status=status, message=msg, control_steps=case.get("control_steps"))
    record["case_wall_s"] = wall
    return record, wall


def run_in_process(case: dict[str, Any]) -> tuple[dict, float]:
    t0 = time.monotonic()
    rec = E.run_case(case)
    wall = time.monotonic() - t0
    rec["case_wall_s"] = wall
    return rec, wall


def worker_main(spec: str) -> int:
    _watch_parent()
    case = json.loads(spec)
    rec = E.run_case(case)
    print(RESULT_PREFIX + json.dumps(rec, default=str), flush=True)
    return 0


# ----------------------------------------------------------------------------------------
# the sweep
# ----------------------------------------------------------------------------------------
def parse_engines(text: str | None, ppo: bool) -> list[str]:
    names = DEFAULT_ENGINES if not text else [s.strip() for s in text.split(",") if s.strip()]
    bad = [n for n in names if n not in E.ENGINES]
    if bad:
        raise SystemExit(f"unknown engine(s) {bad}; expected some of {', '.join(E.ENGINES)}")
    names = list(dict.fromkeys(names))  # the order given (put what matters most first)
    if ppo and "ppo" not in names:
        names.append("ppo")
    return names


def sizes_for(engine: str, args: argparse.Namespace, platform: str) -> list[int]:
    overrides = {}
    for item in args.engine_num_envs:
        name, _, vals = item.partition("=")
        if name not in E.ENGINES or not vals:
            raise SystemExit(f"--engine-num-envs {item!r}: expected ENGINE=LIST")
        overrides[name.strip()] = _ints(vals)
    if engine in overrides:
        return sorted(set(overrides[engine]))
    if engine == "ppo":
        if args.ppo_num_envs:
            return sorted(set(args.ppo_num_envs))
        return [8] if args.quick else DEFAULT_SIZES[platform]["ppo"]
    if engine == "pybullet":
        if args.quick:
            return [1]
        base = {1, common.cpu_count()}
        if args.num_envs:
            base |= {n for n in args.num_envs if n <= common.cpu_count()}
        return sorted(base)
    if args.num_envs:
        return sorted(set(args.num_envs))
    if args.quick:
        return [2]
    table = DEFAULT_SIZES[platform]
    return list(table.get(engine, table["default"]))


def thread_variants(engine: str, args: argparse.Namespace) -> list[int | None]:
    if engine not in ("mujoco", "mujoco-env"):
        return [None]
    out = []
    for item in args.threads.split(","):
        item = item.strip()
        n = common.cpu_count() if item in ("all", "") else int(item)
        if n not in out:
            out.append(n)
    if engine == "mujoco-env" or args.quick:
        out = out[:1]  # the env runs as PPO uses it: every core
    return out


def choose_control_steps(default: int, prev: dict | None, n: int, target_s: float) -> int:
    """Fewer control steps per call at large batches: aim a call at ``target_s`` seconds,
    predicted (pessimistically: rates grow with batch) from the previous size's rate."""
    if not prev or not prev.get("physics_steps_per_s"):
        return default
    per_step = n * prev["substeps"] / prev["physics_steps_per_s"]
    return int(max(1, min(default, math.floor(target_s / max(per_step, 1e-9)))))


def run_seconds(rec: dict) -> float:
    """Time a case spent running (warm-up + timed calls): compile and setup excluded, as they
    hardly grow with the batch while the run does."""
    return float(rec.get("warmup_s") or 0.0) + float(rec.get("run_s") or 0.0)


def write_out(path: Path | None, records: list[dict]) -> None:
    if path is None:
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(records, indent=1, default=str) + "\n")
    tmp.replace(path)


def fmt_rate(x: Any) -> str:
    return "-" if not x else f"{x:,.0f}"


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.worker is not None:
        return worker_main(args.worker)
    try:
        args.env_config = parse_env_config(args.env_config)
    except ValueError as exc:
        parser.error(str(exc))
    from scorpion_mjx.bench import report

    install_signal_handlers()
    t_start = time.monotonic()
    if args.platform == "auto":
        platform, device = probe_platform()
    else:
        platform = args.platform
        device = common.cpu_device() if platform == "cpu" else "gpu"
    engines = parse_engines(args.engines, args.ppo)
    control_steps = args.control_steps or (2 if args.quick else 20)
    min_time = args.min_time if args.min_time is not None else (0.0 if args.quick else 2.0)
    run_id = datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
    print(
        f"scorpion-bench: platform {platform} ({device}); host CPU {common.cpu_device()}; "
        f"engines {','.join(engines)}; {control_steps} control steps per call; "
        f"NPROC={os.environ.get('NPROC')}",
        flush=True,
    )
    records: list[dict] = []
    runner = run_in_process if args.in_process else None
    tmp_cache = None
    if not args.in_process and "JAX_COMPILATION_CACHE_DIR" not in os.environ:
        # A fresh cache per run, inherited by the cases: the start-state reset compiled for one
        # engine is reused by the next at the same batch size, while every rollout's compile
        # time stays real. JAX_COMPILATION_CACHE_DIR, if set, is used as it is.
        tmp_cache = tempfile.mkdtemp(prefix="scorpion-bench-jit-")
        os.environ["JAX_COMPILATION_CACHE_DIR"] = tmp_cache
    try:
        _sweep(
            args, engines, platform, control_steps, min_time, run_id, records, runner, argv,
            t_start, device,
        )  # fmt: skip
    finally:
        if tmp_cache:
            shutil.rmtree(tmp_cache, ignore_errors=True)
    print(flush=True)
    print(report.format_table(records), flush=True)
    total = time.monotonic() - t_start
    print(f"\n{len(records)} records in {total:.0f}s", flush=True)
    if args.out:
        print(f"wrote {args.out}", flush=True)
    return 0


def runs_on_accelerator(engine: str, args: argparse.Namespace) -> bool:
    """Whether ``engine`` steps on JAX's default device (PPO on C MuJoCo does not)."""
    if engine == "ppo":
        return args.ppo_backend != "mujoco"
    return engine in E.JAX_ENGINES and engine != "mujoco-env"


def _sweep(
    args: argparse.Namespace,
    engines: list[str],
    platform: str,
    control_steps: int,
    min_time: float,
    run_id: str,
    records: list[dict],
    runner: Any,
    argv: list[str] | None,
    t_start: float,
    device: str,
) -> None:
    for engine in engines:
        why = E.unavailable(engine, args.ppo_backend)
        if why:
            print(f"[{engine}] skipped: {why}", flush=True)
            rec = common.base_record(engine, engine, 0, status="skipped", message=why)
            rec["run_id"] = run_id
            records.append(rec)
            write_out(args.out, records)
            continue
        for threads in thread_variants(engine, args):
            prev: dict | None = None
            stop: str | None = None
            for n in sizes_for(engine, args, platform):
                case = {
                    "engine": engine,
                    "num_envs": n,
                    "seed": args.seed,
                    "min_time_s": min_time,
                    "threads": threads,
                    "model_path": args.model,
                    "env_config": args.env_config,
                    "ppo_backend": args.ppo_backend,
                    "ppo_updates": args.ppo_updates,
                }
                if engine != "ppo":
                    case["control_steps"] = choose_control_steps(
                        control_steps, prev, n, args.target_call_s
                    )
                elapsed = time.monotonic() - t_start
                timeout = args.case_timeout
                if args.time_budget is not None:
                    left = args.time_budget - elapsed
                    if left <= 5 and stop is None:
                        stop = f"--time-budget {args.time_budget:.0f}s used up"
                    timeout = min(timeout, max(left, 5.0))
                if stop is None and prev and prev.get("physics_steps_per_s") and engine != "ppo":
                    cs = case["control_steps"]
                    need = 2 * n * cs * prev["substeps"] / prev["physics_steps_per_s"]
                    if need > timeout:
                        stop = (
                            f"num_envs={n} would take ~{need:.0f}s (> {timeout:.0f}s timeout) "
                            f"at num_envs={prev['num_envs']}'s rate"
                        )
                tag = f"[{engine}{'' if threads is None else f' x{threads}'} num_envs={n}]"
                if stop:
                    print(f"{tag} skipped: {stop}", flush=True)
                    rec = common.base_record(engine, engine, n, status="skipped", message=stop)
                    rec.update(threads=threads, control_steps=case.get("control_steps"))
                else:
                    cs_txt = f", {case['control_steps']} control steps" if engine != "ppo" else ""
                    print(f"{tag} running{cs_txt} ...", flush=True)
                    if runner is not None:
                        rec, wall = runner(case)
                    else:
                        rec, wall = run_subprocess(case, timeout, platform)
                    print(
                        f"{tag} {rec['status']}: {fmt_rate(rec.get('env_steps_per_s'))} env "
                        f"steps/s, {fmt_rate(rec.get('physics_steps_per_s'))} physics steps/s, "
                        f"compile {rec.get('compile_s') or 0:.1f}s, case {wall:.0f}s"
                        + (f" - {rec['message'][:200]}" if rec["status"] != "ok" else ""),
                        flush=True,
                    )
                    if rec["status"] != "ok":
                        stop = f"stopped after {rec['status']} at num_envs={n}"
                    elif engine != "ppo" and run_seconds(rec) > args.slow_s:
                        stop = (
                            f"num_envs={n} ran {run_seconds(rec):.0f}s after compiling "
                            f"(> --slow-s {args.slow_s:.0f})"
                        )
                    if rec["status"] == "ok":
                        prev = rec
                on_host = rec.get("platform") == "cpu"
                if on_host and platform != "cpu" and runs_on_accelerator(engine, args):
                    # a case the parent recorded (skipped, timed out, crashed) ran, or would
                    # have run, on the accelerator: file it there, not under the host CPU
                    rec["device"], rec["platform"] = device, platform
                rec["run_id"] = run_id
                if args.note:
                    rec["note"] = args.note
                rec["argv"] = sys.argv[1:] if argv is None else list(argv)
                records.append(rec)
                write_out(args.out, records)


if __name__ == "__main__":
    sys.exit(main())
