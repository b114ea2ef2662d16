"""The pieces that make ``python train.py`` fast on a GPU, checked on the CPU.

MJX implementation choice, the persistent compilation cache, the compile log, the criterion
check of checkpoints in C MuJoCo worker processes, the stop at the criterion, and the
time-to-criterion benchmark records. Their GPU timings are benchmarks (docs/benchmarks/), not
tests.
"""

from __future__ import annotations

import io
import json
import time
from pathlib import Path

import pytest

from scorpion_mjx.training.impl_choice import choose_mjx_impl


# ----------------------------------------------------------------------------------------
# MJX implementation
# ----------------------------------------------------------------------------------------
def test_warp_is_chosen_only_on_one_cuda_gpu_with_warp_installed():
    assert choose_mjx_impl({}, platform="gpu", device_count=1, warp_available=True) == (
        "warp",
        "CUDA GPU and NVIDIA Warp installed",
    )
    impl, why = choose_mjx_impl({}, platform="gpu", device_count=1, warp_available=False)
    assert impl == "jax" and "pip install -e '.[gpu]'" in why
    impl, why = choose_mjx_impl({}, platform="cpu", device_count=1, warp_available=True)
    assert impl == "jax" and "cpu" in why
    impl, why = choose_mjx_impl({}, platform="gpu", device_count=2, warp_available=True)
    assert impl == "jax" and "2 devices" in why
    # what the user set is what runs
    assert choose_mjx_impl(
        {"mjx_impl": "jax"}, platform="gpu", device_count=1, warp_available=True
    ) == ("jax", "set in env_config")


def test_the_log_says_which_implementation_runs_and_why():
    from scorpion_mjx.training.presets import get_preset
    from scorpion_mjx.training.runner import describe_physics, resolved_env_config

    cfg = get_preset("fast")
    text = describe_physics(cfg)
    assert text.startswith("env=scorpion backend=mjx mjx_impl=jax (")  # this CPU
    assert resolved_env_config(cfg)["mjx_impl"] == "jax"
    assert "mjx_impl" not in resolved_env_config(get_preset("cpu"))  # C MuJoCo backend


# ----------------------------------------------------------------------------------------
# compilation cache
# ----------------------------------------------------------------------------------------
def test_compile_cache_directory_precedence(monkeypatch, tmp_path):
    from scorpion_mjx.training import compile_cache

    for var in ("SCORPION_MJX_CACHE_DIR", "JAX_COMPILATION_CACHE_DIR", "XDG_CACHE_HOME"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.delenv("SCORPION_MJX_COMPILE_CACHE", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert compile_cache.resolve("auto") == (
        tmp_path / "home" / ".cache" / "scorpion_mjx" / "jax",
        "default",
    )
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert compile_cache.resolve("auto")[0] == tmp_path / "xdg" / "scorpion_mjx" / "jax"
    monkeypatch.setenv("JAX_COMPILATION_CACHE_DIR", str(tmp_path / "jaxvar"))
    assert compile_cache.resolve("auto") == (tmp_path / "jaxvar", "JAX_COMPILATION_CACHE_DIR")
    assert compile_cache.resolve(str(tmp_path / "mine")) == (tmp_path / "mine", "--compile-cache")
    assert compile_cache.resolve("off")[0] is None
    monkeypatch.setenv("SCORPION_MJX_COMPILE_CACHE", "off")
    assert compile_cache.resolve("auto") == (None, "off (SCORPION_MJX_COMPILE_CACHE)")


def test_compile_cache_enable_points_jax_at_the_directory(monkeypatch, tmp_path):
    import jax

    from scorpion_mjx.training import compile_cache

    monkeypatch.delenv("SCORPION_MJX_COMPILE_CACHE", raising=False)
    before = jax.config.jax_compilation_cache_dir
    try:
        path, why = compile_cache.enable(str(tmp_path / "cache"))
        assert path == tmp_path / "cache" and path.is_dir()
        assert jax.config.jax_compilation_cache_dir == str(path)
        blocked = tmp_path / "file"
        blocked.write_text("not a directory")
        path, why = compile_cache.enable(str(blocked / "sub"))
        assert path is None and why.startswith("off: cannot create")
    finally:
        jax.config.update("jax_compilation_cache_dir", before)


# ----------------------------------------------------------------------------------------
# compile log
# ----------------------------------------------------------------------------------------
def test_compile_log_reads_module_lines_printed_by_several_threads_at_once():
    """print() writes a line and its newline separately; Warp's parallel builds print from
    threads at once, so lines are assembled per thread, not spliced."""
    import io
    import threading

    from scorpion_mjx.training.compile_log import _Tee

    lines, sink = [], io.StringIO()
    tee = _Tee(sink, lines.append)
    go = threading.Barrier(4)

    def printer(k):
        go.wait()
        for i in range(50):
            tee.write(f"Module m{k}_{i} load on device 'cuda:0' took 1.00 ms  (compiled)")
            tee.write("\n")

    threads = [threading.Thread(target=printer, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(lines) == 200 and all(line.count("Module") == 1 for line in lines)
    assert sink.getvalue().count("\n") == 200  # everything written through


def test_compile_log_names_programs_by_window_and_reads_warp_module_loads(capsys):
    import jax
    import jax.numpy as jnp

    from scorpion_mjx.training import compile_log as cl

    log = cl.CompileLog()
    with log:
        jax.jit(lambda x: jnp.cos(x) + 1.0)(jnp.ones(5)).block_until_ready()
        log.mark(cl.TRAINING_START)
        jax.jit(lambda x: jnp.sin(x) * 3.0)(jnp.ones(7)).block_until_ready()
        log.mark(cl.FIRST_EPOCH_END)
        print(
            "Module mujoco_warp._src.io 1a2b3c4 load on device 'cuda:0' took 1500.00 ms  (compiled)"
        )
        print("Module mujoco_warp._src.smooth load on device 'cuda:0' took 20.00 ms  (cached)")
    summary = log.summary()
    groups = summary["jax_by_group_s"]
    assert "before training (setup, first eval)" in groups
    assert "training step (first epoch)" in groups
    assert summary["warp_modules"] == 2 and summary["warp_compiled"] == 1
    assert summary["warp_compile_s"] == pytest.approx(1.5)
    assert "took 1500.00 ms" in capsys.readouterr().out  # the lines are still printed
    assert cl.group_of("jit(reset)", 0.0, {}) == "env reset / init"
    assert {"end", "thread"} <= set(summary["warp_events"][0])
    assert cl.group_of("jit(_fun)", 5.0, {"training_start": 1.0, "first_epoch_end": 9.0}) == (
        "training step (first epoch)"
    )
    assert cl.group_of("jit(_fun)", 10.0, {"training_start": 1.0, "first_epoch_end": 9.0}) == (
        "after the first epoch (evals, recompiles)"
    )


# ----------------------------------------------------------------------------------------
# criterion check
# ----------------------------------------------------------------------------------------
class _SavableController:
    """The heading baseline, saved like a ``Policy`` (the watcher writes what it checks)."""

    def __init__(self, cfg, broken=False):
        from scorpion_mjx.evaluation.controllers import HeadingController

        self.inner, self.broken = HeadingController(cfg), broken

    def __call__(self, obs):
        return self.inner(obs)

    def save(self, path):
        Path(path).write_bytes(b"heading baseline")


def test_process_age_counts_from_the_process_start():
    from scorpion_mjx.training.criterion import process_age_s

    a = process_age_s()
    time.sleep(0.05)
    assert 0 < a < process_age_s()


def _watch_heading(tmp_path, spec, *, workers, steps, timeout):
    """A CriterionWatcher checking the heading controller, offered ``steps`` (process_s 1, 2,
    ...) and waited for; returns it (closed) and its log lines."""
    from scorpion_mjx.task import TaskConfig
    from scorpion_mjx.training.criterion import CriterionWatcher

    cfg = TaskConfig(observation="heading_frame")
    lines = []
    watcher = CriterionWatcher(
        tmp_path, cfg, lambda params, step: _SavableController(cfg), spec=spec, workers=workers,
        log=lines.append,
    )  # fmt: skip
    try:
        for i, step in enumerate(steps, start=1):
            watcher.offer(step, None, process_s=float(i))
        assert watcher.wait_idle(timeout=timeout)
    finally:
        watcher.close()
    return watcher, lines


def test_criterion_watcher_checks_the_newest_checkpoint_and_finds_the_criterion(tmp_path):
    from scorpion_mjx.training.criterion import CriterionSpec, load_results

    # a short protocol so the test is cheap: 2 starts x 60 s, 1 of 2 must converge
    spec = CriterionSpec(criterion=1, runs=2, steps=600, seed=5)
    # 200 and 300 are offered while 100 may still be waiting
    watcher, lines = _watch_heading(tmp_path, spec, workers=2, steps=(100, 200, 300), timeout=240)
    checked = [r["step"] for r in watcher.results]
    assert checked[-1] == 300  # the newest is always checked
    assert sorted(checked + watcher.skipped) == [100, 200, 300]
    assert watcher.hit is not None and watcher.hit["step"] == min(checked)
    assert watcher.hit["converged"] >= 1 and watcher.hit["process_s"] in (1.0, 2.0, 3.0)
    saved = load_results(tmp_path)
    assert saved["hit"]["step"] == watcher.hit["step"] and saved["spec"]["seed"] == 5
    assert any("criterion met" in line for line in lines)


def test_a_failing_criterion_check_is_reported_and_stops_checking(tmp_path):
    from scorpion_mjx.task import TaskConfig
    from scorpion_mjx.training.criterion import CriterionSpec, CriterionWatcher

    def broken(params, step):
        raise RuntimeError("cannot export this")

    lines = []
    watcher = CriterionWatcher(
        tmp_path, TaskConfig(), broken, spec=CriterionSpec(runs=2, criterion=1, steps=10),
        workers=1, log=lines.append,
    )  # fmt: skip
    try:
        watcher.offer(10, None)
        assert watcher.wait_idle(timeout=60)
        watcher.offer(20, None)  # ignored once the check failed
        assert watcher.wait_idle(timeout=5)
    finally:
        watcher.close()
    assert "cannot export this" in watcher.error and watcher.hit is None
    assert any("training goes on without it" in line for line in lines)


def test_a_check_cut_short_by_the_runs_end_is_no_failure(monkeypatch, tmp_path):
    """The run closes the watcher at the criterion while a confirm seed is still running: the
    pool, shut down, refuses that check's next submission. Seen on one H100 (2026-12-22) as a
    traceback and a recorded error after a run had met the criterion."""
    import threading

    from scorpion_mjx.evaluation import protocols
    from scorpion_mjx.task import TaskConfig
    from scorpion_mjx.training.criterion import CriterionSpec, CriterionWatcher, load_results

    calls, confirming = [], threading.Event()
    holder = {}

    def random_starts(engine, model_path, task_config, policy, *, runs, seed, **kw):
        calls.append(seed)
        if seed == 7:  # the confirm seed: wait for close(), then fail as the shut pool does
            confirming.set()
            while not holder["watcher"]._closing:
                time.sleep(0.01)
            raise RuntimeError("cannot schedule new futures after shutdown")
        return {"converged": 2, "runs": runs, "mean_final_error_cm": 1.0,
                "invalid_physics_runs": 0}, None  # fmt: skip

    monkeypatch.setattr(protocols, "random_starts", random_starts)
    cfg = TaskConfig(observation="heading_frame")
    lines = []
    spec = CriterionSpec(criterion=2, runs=2, steps=10, seed=5, confirm_seeds=(7,))
    watcher = CriterionWatcher(
        tmp_path, cfg, lambda params, step: _SavableController(cfg), spec=spec, workers=1,
        log=lines.append,
    )  # fmt: skip
    holder["watcher"] = watcher
    watcher.offer(100, None, process_s=1.0)
    assert confirming.wait(timeout=60)
    watcher.close()
    assert calls == [5, 7]
    assert watcher.error is None and watcher.hit is None
    assert any("check cut short by the run's end" in line for line in lines)
    assert not any("Traceback" in line for line in lines)
    assert load_results(tmp_path) is None or load_results(tmp_path)["error"] is None


def test_criterion_spec_rejects_bad_values():
    from scorpion_mjx.training.criterion import CriterionSpec

    with pytest.raises(ValueError, match="criterion 26"):
        CriterionSpec(criterion=26)
    with pytest.raises(ValueError, match="steps"):
        CriterionSpec(steps=0)


def _fake_random_starts(converged_by_seed, calls):
    def random_starts(engine, model_path, task_config, policy, *, runs, seed, **kw):
        calls.append(seed)
        c = converged_by_seed[seed]
        return {"converged": c, "runs": runs, "mean_final_error_cm": 1.0,
                "invalid_physics_runs": 0}, None  # fmt: skip

    return random_starts


@pytest.mark.parametrize(
    "converged, expect_hit, expect_calls",
    [
        ({5: 2, 7: 2, 8: 2}, True, [5, 7, 8]),  # passes all three
        ({5: 2, 7: 0, 8: 2}, False, [5, 7]),  # a confirm seed fails: no hit, later ones not run
        ({5: 0, 7: 2, 8: 2}, False, [5]),  # the selection seed fails: no confirm run at all
    ],
)
def test_confirm_seeds_must_pass_too(monkeypatch, tmp_path, converged, expect_hit, expect_calls):
    from scorpion_mjx.evaluation import protocols
    from scorpion_mjx.training.criterion import CriterionSpec, load_results

    calls = []
    monkeypatch.setattr(protocols, "random_starts", _fake_random_starts(converged, calls))
    spec = CriterionSpec(criterion=2, runs=2, steps=10, seed=5, confirm_seeds=(7, 8))
    watcher, lines = _watch_heading(tmp_path, spec, workers=1, steps=(100,), timeout=60)
    assert watcher.error is None
    assert calls == expect_calls
    assert (watcher.hit is not None) == expect_hit
    entry = load_results(tmp_path)["checks"][0]
    assert entry["met"] == expect_hit
    assert [c["seed"] for c in entry["confirm"]] == expect_calls[1:]
    assert ("criterion met" in lines[-1]) == expect_hit


def test_confirm_seeds_never_touch_the_unseen_report_seeds():
    from scorpion_mjx.training.criterion import CriterionSpec
    from scorpion_mjx.training.presets import get_preset

    for bad in ((2,), (4, 3), (1,)):  # report seeds 2 and 3, the selection seed 1
        with pytest.raises(ValueError, match="must differ"):
            CriterionSpec(confirm_seeds=bad)
    with pytest.raises(ValueError, match="repeat"):
        CriterionSpec(confirm_seeds=(4, 4))
    fast = get_preset("fast")
    with pytest.raises(ValueError, match="criterion_confirm_seeds: confirm seeds"):
        fast.replace(criterion_confirm_seeds=(3,)).validate()
    with pytest.raises(ValueError, match="needs criterion_check"):
        get_preset("smoke").replace(criterion_confirm_seeds=(4,)).validate()
    fast.replace(criterion_confirm_seeds=(4, 5)).validate()


def test_confirm_seeds_from_the_command_line():
    from scorpion_mjx.training.cli import build_parser, config_from_args

    args = build_parser().parse_args(["--preset", "fast", "--criterion-confirm-seeds", "4,5"])
    assert config_from_args(args).criterion_confirm_seeds == (4, 5)


def test_stop_at_criterion_needs_the_check():
    from scorpion_mjx.training.presets import get_preset

    with pytest.raises(ValueError, match="stop_at_criterion needs criterion_check"):
        get_preset("smoke").replace(stop_at_criterion=True).validate()
    with pytest.raises(ValueError, match="criterion_check needs env=scorpion"):
        get_preset("smoke").replace(env="pointmass", criterion_check=True).validate()


def test_a_run_stops_at_the_checkpoint_that_met_the_criterion(monkeypatch, tmp_path):
    """The stop is a planned end: the run exports the checkpoint the check passed (not the
    newest one), and ``timings.json`` holds the time to criterion from the process start."""
    from scorpion_mjx.policy import Policy
    from scorpion_mjx.training import criterion
    from scorpion_mjx.training.pointmass import PointMassEnv
    from scorpion_mjx.training.presets import get_preset
    from scorpion_mjx.training.runner import make_task, run_training

    offered = []

    class FakeWatcher:
        """Passes the first checkpoint offered; its result "arrives" one interval later."""

        def __init__(self, run_dir, task_config, to_policy, **kw):
            self.spec, self.seed, self.workers, self.hit = criterion.CriterionSpec(), 1, 1, None
            self.to_policy = to_policy

        def offer(self, step, params, process_s=None):
            offered.append(step)
            self.to_policy(params, step)  # the run's exporter works on live params
            if len(offered) == 2:
                self.hit = {"step": offered[0], "process_s": 12.5, "converged": 25, "runs": 25}

        def wait_idle(self, timeout=None):
            return True

        def close(self, wait=False):
            pass

    monkeypatch.setattr(criterion, "CriterionWatcher", FakeWatcher)
    cfg = get_preset("smoke").replace(
        task={"episode_steps": 50}, num_envs=16, batch_size=16, num_minibatches=4,
        unroll_length=10, num_timesteps=102_400, num_evals=6, num_eval_envs=16,
        run_evals=False, criterion_check=True, stop_at_criterion=True, evaluate=False,
        compile_cache="off",
    )  # fmt: skip
    stream = io.StringIO()
    res = run_training(cfg, run_dir=tmp_path / "run", env=PointMassEnv(make_task(cfg)),
                       stream=stream)  # fmt: skip
    text = stream.getvalue()
    assert offered == [20_480, 40_960], text
    assert "met the criterion" in text and "[eval 4/" not in text
    assert Policy.load(res.policy_path).metadata["training_env_steps"] == 20_480
    timings = json.loads((res.run_dir / "timings.json").read_text())
    assert timings["time_to_criterion_s"] == 12.5 and timings["env_steps_to_criterion"] == 20_480
    meta = json.loads(
        (res.run_dir / "checkpoints" / f"{20_480:012d}" / "scorpion_meta.json").read_text()
    )
    assert meta["process_s"] > 0
    assert (res.run_dir / "compile_log.json").is_file()


# ----------------------------------------------------------------------------------------
# time-to-criterion records
# ----------------------------------------------------------------------------------------
def _swept_run(root: Path, step: int | None, process_s: float = 71.5) -> Path:
    run = root / "fast-s3"
    (run / "sweep").mkdir(parents=True)
    (run / "config.json").write_text(json.dumps({
        "train": {"preset": "fast", "seed": 3, "num_envs": 8192, "backend": "mjx"},
        "devices": {"devices": ["NVIDIA H100 80GB HBM3"], "platform": "gpu", "host": "h"},
        "versions": {"jax": "0.11.2"}, "created": "2026-12-17T10:00:00",
        "mjx_impl": {"impl": "warp", "why": "CUDA GPU and NVIDIA Warp installed"},
    }))  # fmt: skip
    (run / "timings.json").write_text(json.dumps({"compile_s": 30.0, "wall_s": 90.0}))
    (run / "sweep" / "sweep.json").write_text(json.dumps({
        "criterion_met": step is not None, "env_steps_to_criterion": step,
        "report_converged": [25, 24], "report_seeds": [2, 3], "select_seed": 1,
        "pick": {"select": {"converged": 24}},
    }))  # fmt: skip
    if step:
        ck = run / "checkpoints" / f"{step:012d}"
        ck.mkdir(parents=True)
        (ck / "scorpion_meta.json").write_text(json.dumps({"process_s": process_s}))
    return run


def test_train_records_come_from_swept_runs_and_render_in_the_benchmarks_page(tmp_path):
    from scorpion_mjx.bench import report
    from scorpion_mjx.training import record

    rec = record.build_record(_swept_run(tmp_path, 5_242_880), cache="cold")
    assert rec["engine"] == "train" and rec["impl"] == "warp" and rec["seed"] == 3
    assert rec["time_to_criterion_s"] == 71.5 and rec["env_steps"] == 5_242_880
    assert rec["converged_unseen"] == [25, 24] and rec["cache"] == "cold"
    assert report.validate_record(rec) == []
    assert report.validate_record({**rec, "cache": "lukewarm"})  # a bad record is caught
    out = tmp_path / "train.json"
    assert record.main([str(tmp_path / "fast-s3"), "--cache", "cold", "--out", str(out)]) == 0
    page = report.render_markdown([], None, [], report.load([out]))
    assert "Time to the paper's criterion" in page
    assert "| fast | warp | 3 | cold | 72 s | 30.0 | 5,242,880 | 25/25 + 24/25 |" in page
    with pytest.raises(record.RecordError, match="is this a training run directory"):
        record.build_record(tmp_path, cache="cold")
    (tmp_path / "fast-s3" / "sweep" / "sweep.json").unlink()
    with pytest.raises(record.RecordError, match="sweep it first"):
        record.build_record(tmp_path / "fast-s3", cache="cold")
    with pytest.raises(record.RecordError, match="cache must be"):
        record.build_record(tmp_path / "fast-s3", cache="hot")


def test_runs_that_fell_short_or_were_cut_are_records_too(tmp_path):
    """A run whose in-run check never met the criterion needs no sweep, and one cut before
    timings.json takes its compile time and env steps from its other files; a run whose check
    met the criterion still needs the sweep (its unseen seeds)."""
    from scorpion_mjx.bench import report
    from scorpion_mjx.training import record

    run = _swept_run(tmp_path, None)
    (run / "sweep" / "sweep.json").unlink()
    (run / "timings.json").unlink()
    (run / "criterion").mkdir()
    checks = [{"step": 655_360 * (i + 1), "converged": c} for i, c in enumerate([3, 21, 17])]
    check = {"spec": {"seed": 1}, "hit": None, "checks": checks}
    (run / "criterion" / "criterion.json").write_text(json.dumps(check))
    (run / "compile_log.json").write_text(json.dumps({"jax_total_s": 41.5, "jax_events": []}))
    (run / "progress.csv").write_text("env_steps,wall_s\n655360,60.1\n1966080,75.5\n")
    rec = record.build_record(run, cache="cold")
    assert rec["status"] == "not met" and rec["cut"] is True
    assert rec["time_to_criterion_s"] is None and rec["env_steps"] is None
    assert rec["converged_select"] == 21 and rec["converged_unseen"] == []
    assert rec["compile_s"] == 41.5 and rec["env_steps_trained"] == 1_966_080
    assert rec["run_wall_s"] == 75.5 and report.validate_record(rec) == []
    out = tmp_path / "short.json"
    assert record.main([str(run), "--cache", "cold", "--out", str(out)]) == 0
    page = report.render_markdown([], None, [], report.load([out]))
    assert "| 3 | cold | not met by 1,966,080 env steps (run cut) | 41.5 | - |" in page
    check["hit"] = {"step": 1_966_080, "process_s": 75.0}
    (run / "criterion" / "criterion.json").write_text(json.dumps(check))
    with pytest.raises(record.RecordError, match="met the criterion; sweep it first"):
        record.build_record(run, cache="cold")


def test_progress_lines_come_in_the_first_interval_without_brax_evals(tmp_path):
    """With Brax's evals off (the GPU presets' setting, also run on CPUs) Brax never calls
    progress_fn at step 0; the first interval must still print its progress lines (a run
    whose first interval is minutes long would otherwise say nothing until its end), and be a
    row of progress.csv with its env steps/s, on a resumed run too."""
    from scorpion_mjx.training.checkpoints import list_checkpoints
    from scorpion_mjx.training.pointmass import PointMassEnv
    from scorpion_mjx.training.presets import get_preset
    from scorpion_mjx.training.progress import read_csv
    from scorpion_mjx.training.runner import make_task, run_training

    cfg = get_preset("smoke").replace(
        env="pointmass", task={"episode_steps": 50}, num_envs=16, batch_size=16,
        num_minibatches=4, unroll_length=10, num_timesteps=40_960, num_evals=3,
        num_eval_envs=16, run_evals=False, evaluate=False, compile_cache="off",
        progress_every_s=1e-9,
    )  # fmt: skip
    stream = io.StringIO()
    run_training(cfg, run_dir=tmp_path / "run", env=PointMassEnv(make_task(cfg)), stream=stream)
    text = stream.getvalue()
    first_eval = text.index("[eval 1/")
    assert "training: step" in text[:first_eval], text
    # ... and every interval, a resumed run's first included, is a timed row of progress.csv
    # (no step-0 eval stands in for it)
    longer = cfg.replace(num_timesteps=2 * cfg.num_timesteps)
    run_training(longer, resume=tmp_path / "run", env=PointMassEnv(make_task(cfg)), stream=stream)
    rows = read_csv(tmp_path / "run" / "progress.csv")
    saved = [int(p.name) for p in list_checkpoints(tmp_path / "run")]
    assert [int(r["env_steps"]) for r in rows] == saved and len(saved) >= 4, (rows, saved)
    assert all(r["env_steps_per_s"] is not None for r in rows), rows


def test_the_learning_curve_of_a_run_without_brax_evals_says_so(tmp_path):
    """progress.csv without eval columns (run_evals off) still gives a figure, without
    matplotlib's empty-legend warning, that names where the curve is instead."""
    import warnings

    from scorpion_mjx.training.progress import plot_learning_curve

    (tmp_path / "progress.csv").write_text(
        "env_steps,wall_s,eval_return,final_distance_cm\n655360,300,,\n1310720,600,,\n"
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = plot_learning_curve(tmp_path)
    assert out is not None and out.stat().st_size > 0
