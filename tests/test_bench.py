"""The rollout benchmark (``python -m scorpion_mjx.bench``): engines, JSON schema, report.

Cases run in this process (``engines.run_case``), batch <= 4, 2 control steps. The MJX case
compiles the env step, the raw physics and a reset (each tens of seconds on a small CPU), so
it is marked slow; the C engines, PyBullet and the report are quick.
"""

from __future__ import annotations

import importlib.util
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from markers import needs_warp

from scorpion_mjx.bench import __main__ as cli
from scorpion_mjx.bench import common, options, report
from scorpion_mjx.bench import engines as E

HAVE_PYBULLET = importlib.util.find_spec("pybullet") is not None


def _model_substeps() -> int:
    from scorpion_mjx.envs import EnvConfig, load_model, substeps_for
    from scorpion_mjx.task import TaskConfig

    return substeps_for(load_model(None, EnvConfig()), TaskConfig())


MODEL_SUBSTEPS = _model_substeps()


def quick_case(engine: str, num_envs: int = 2, **extra) -> dict:
    case = {"engine": engine, "num_envs": num_envs, "control_steps": 2, "min_time_s": 0.0}
    case.update(extra)
    return E.run_case(case)


def assert_sane(rec: dict, engine: str, num_envs: int) -> None:
    assert rec["status"] == "ok", rec.get("message")
    assert rec["engine"] == engine
    assert rec["num_envs"] == num_envs
    assert rec["env_steps_per_s"] > 0 and math.isfinite(rec["env_steps_per_s"])
    assert rec["physics_steps_per_s"] == pytest.approx(rec["env_steps_per_s"] * rec["substeps"])
    assert rec["substeps"] == MODEL_SUBSTEPS  # 0.1 s control step / the model's timestep
    assert rec["nan_count"] == 0
    assert rec["compile_s"] >= 0
    assert rec["peak_mem_bytes"] > 0
    for key in common.REQUIRED_FIELDS:
        assert key in rec, key
    assert report.validate_record(rec) == []
    json.dumps(rec)  # serialisable as is


# ----------------------------------------------------------------------------------------
# engines
# ----------------------------------------------------------------------------------------
def test_mujoco_rollout_engine_all_cores_and_one():
    for threads in (common.cpu_count(), 1):
        rec = quick_case("mujoco", num_envs=3, threads=threads)
        assert_sane(rec, "mujoco", 3)
        assert rec["threads"] == threads
        assert rec["compile_s"] == 0.0


def test_env_on_c_mujoco_engine():
    rec = quick_case("mujoco-env", num_envs=4)
    assert_sane(rec, "mujoco-env", 4)
    assert rec["invalid_count"] == 0


@pytest.mark.slow
@pytest.mark.timeout(400)
def test_mjx_env_and_raw_engines(tmp_path):
    import jax

    # The reset that builds the start states is the same program for both: compile it once.
    old = jax.config.jax_compilation_cache_dir
    jax.config.update("jax_compilation_cache_dir", str(tmp_path / "jit"))
    try:
        env_rec = quick_case("mjx", num_envs=2)
        raw_rec = quick_case("mjx-raw", num_envs=2)
    finally:
        jax.config.update("jax_compilation_cache_dir", old)
    assert_sane(env_rec, "mjx", 2)
    assert_sane(raw_rec, "mjx-raw", 2)
    for rec in (env_rec, raw_rec):
        assert rec["compile_s"] > 0  # measured apart from the run
        assert rec["timed_control_steps"] == 2
        assert rec["platform"] == "cpu" and "cores" in rec["device"]
    assert env_rec["invalid_count"] == 0


@pytest.mark.skipif(not HAVE_PYBULLET, reason="pybullet not installed")
def test_pybullet_engine():
    rec = quick_case("pybullet", num_envs=1)
    assert_sane(rec, "pybullet", 1)
    assert "no batched stepping" in rec["message"]
    assert rec["max_loop_gap_m"] < 5e-3


@pytest.mark.skipif(not HAVE_PYBULLET, reason="pybullet not installed")
def test_pybullet_loop_closures_hold_while_walking():
    """After 1 s of walking with both cranks at 3.5 rad/s every loop gap stays < 5 mm."""
    import mujoco

    from scorpion_mjx.bench.pybullet_engine import BulletScorpion, parse_loops
    from scorpion_mjx.paths import scene_path, urdf_path
    from scorpion_mjx.task import TaskConfig, action_to_controls

    loops = parse_loops(urdf_path())
    m = mujoco.MjModel.from_xml_path(str(scene_path()))
    assert len(loops) == m.neq == 20
    sim = BulletScorpion()
    try:
        assert len(sim.loops) == 20
        sim.reset(m.key_qpos[0])
        assert sim.loop_gaps().max() < 1e-6  # the closures coincide at the home pose
        x0 = sim.base_position()
        cfg = TaskConfig()
        ctrl = np.zeros(m.nu)
        ctrl[:3] = action_to_controls(np.array([1.0, 1.0, 0.0]), cfg, np)
        assert ctrl[0] == pytest.approx(3.5)
        worst = 0.0
        for _ in range(10):  # 10 control steps of 0.1 s
            sim.step(ctrl, substeps=MODEL_SUBSTEPS)
            worst = max(worst, float(sim.loop_gaps().max()))
        assert worst < 5e-3, f"loop gap {1000 * worst:.2f} mm"
        x1 = sim.base_position()
        assert np.all(np.isfinite(x1))
        assert x1[0] - x0[0] > 0.01  # it walks forward (+x)
    finally:
        sim.close()


def test_unavailable_engine_is_a_clean_skip(monkeypatch):
    monkeypatch.setattr(E, "unavailable", lambda engine, ppo_backend=None: "not here")
    rec = quick_case("warp")
    assert rec["status"] == "skipped" and rec["message"] == "not here"
    assert report.validate_record(rec) == []


def test_failure_becomes_a_record():
    rec = E.run_case({"engine": "pybullet", "num_envs": 10_000, "control_steps": 1})
    if HAVE_PYBULLET:
        assert rec["status"] == "error" and "no batched stepping" in rec["message"]
    rec = E.run_case({"engine": "nope", "num_envs": 1})
    assert rec["status"] == "error" and "unknown engine" in rec["message"]


def test_oom_classification():
    assert common.is_oom(RuntimeError("RESOURCE_EXHAUSTED: Out of memory allocating 1GiB"))
    assert not common.is_oom(ValueError("shapes do not match"))


def test_action_stream_is_seeded_and_in_range():
    a, b = common.action_table(0), common.action_table(0)
    np.testing.assert_array_equal(a, b)
    assert a.shape == (common.ACTION_PERIOD, common.ACTION_ENVS, 3)
    assert a.min() >= -1 and a.max() <= 1
    assert not np.array_equal(a, common.action_table(1))
    np.testing.assert_array_equal(common.actions_at(a, 65, 300)[257], a[1, 1])


def test_ppo_config_layout():
    cfg = E.ppo_config(8192, "mjx")
    cfg.validate()
    assert (cfg.num_envs, cfg.batch_size, cfg.num_minibatches) == (8192, 512, 16)
    assert cfg.num_timesteps == 4 * cfg.env_steps_per_update()
    assert cfg.evaluate is False
    for n in (8, 64, 1000, 4096):
        E.ppo_config(n, "mujoco").validate()


# ----------------------------------------------------------------------------------------
# the CLI
# ----------------------------------------------------------------------------------------
def test_cli_quick_in_process_writes_json(tmp_path, capsys):
    out = tmp_path / "bench.json"
    rc = cli.main(
        ["--quick", "--engines", "mujoco", "--in-process", "--platform", "cpu", "--out", str(out)]
    )
    assert rc == 0
    text = capsys.readouterr().out
    assert "C MuJoCo rollout" in text and "physics steps/s" in text
    records = json.loads(out.read_text())
    assert isinstance(records, list) and len(records) == 1
    rec = records[0]
    assert_sane(rec, "mujoco", 2)
    assert rec["control_steps"] == 2
    for key in ("engine", "device", "num_envs", "physics_steps_per_s", "env_steps_per_s"):
        assert key in rec
    for key in ("compile_s", "timestamp", "host", "versions", "nan_count", "peak_mem_bytes"):
        assert key in rec
    assert rec["versions"]["mujoco"] and rec["versions"]["jax"]


def test_cli_kills_a_case_at_its_timeout():
    case = {"engine": "mujoco", "num_envs": 2, "control_steps": 2, "min_time_s": 0.0}
    rec, wall = cli.run_subprocess(case, timeout=1.0, platform="cpu")
    assert rec["status"] == "timeout" and "killed after" in rec["message"]
    assert wall < 40
    assert report.validate_record(rec) == []


def test_cli_sweep_logic():
    args = cli.build_parser().parse_args(["--engine-num-envs", "mujoco=64,8"])
    assert cli.sizes_for("mujoco", args, "cpu") == [8, 64]
    assert cli.sizes_for("mjx", args, "gpu")[-1] == 131072
    assert cli.sizes_for("pybullet", args, "cpu") == sorted({1, common.cpu_count()})
    quick = cli.build_parser().parse_args(["--quick"])
    assert cli.sizes_for("mjx", quick, "cpu") == [2]
    assert cli.thread_variants("mujoco", args) == sorted({common.cpu_count(), 1}, reverse=True)
    assert cli.parse_engines("mujoco,mjx", ppo=True) == ["mujoco", "mjx", "ppo"]  # as given
    with pytest.raises(SystemExit):
        cli.parse_engines("mjx,bogus", ppo=False)
    # Control steps per call shrink so that a call lasts about the target time.
    prev = {"physics_steps_per_s": 1000.0, "substeps": 20}
    assert cli.choose_control_steps(20, None, 256, 10.0) == 20
    assert cli.choose_control_steps(20, prev, 1, 10.0) == 20
    assert cli.choose_control_steps(20, prev, 100, 10.0) == 5
    assert cli.choose_control_steps(20, prev, 10**6, 10.0) == 1


def test_cli_help_runs():
    res = subprocess.run(
        [sys.executable, "-m", "scorpion_mjx.bench", "--help"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert res.returncode == 0
    assert "--num-envs" in res.stdout and "--ppo" in res.stdout


# ----------------------------------------------------------------------------------------
# report and docs
# ----------------------------------------------------------------------------------------
def sample_records() -> list[dict]:
    def rec(engine, label, device, n, rate, status="ok", **kw):
        r = common.base_record(engine, label, n, status=status)
        r.update(device=device, substeps=20, control_steps=20, compile_s=12.5)
        if status == "ok":
            r.update(physics_steps_per_s=rate, env_steps_per_s=rate / 20, nan_count=0)
            r.update(peak_mem_bytes=3 * 2**30)
        r.update(kw)
        return r

    gpu = "NVIDIA H100 80GB HBM3"
    cpu = "Intel(R) Xeon(R) Processor (2 cores)"
    return [
        rec("mjx", "MJX env step", gpu, 1024, 5e4),
        rec("mjx", "MJX env step", gpu, 4096, 2e5),
        rec("mjx", "MJX env step", gpu, 131072, None, status="oom", message="RESOURCE_EXHAUSTED"),
        rec("mujoco", "C MuJoCo rollout, 2 threads", cpu, 1, 2e4),
        rec("mujoco", "C MuJoCo rollout, 2 threads", cpu, 32, 5e4),
        rec("ppo", "Brax PPO training (mjx backend)", gpu, 8192, 6e5),
        common.base_record("warp", "warp", 0, status="skipped", message="no warp here"),
    ]


def test_report_renders_docs_and_plot(tmp_path):
    src = tmp_path / "sample.json"
    src.write_text(json.dumps(sample_records()))
    docs = tmp_path / "docs" / "benchmarks.md"
    png = tmp_path / "docs" / "images" / "bench_steps_per_s.png"
    rc = report.main([str(src), "--docs", str(docs), "--plot", str(png)])
    assert rc == 0
    page = docs.read_text()
    assert "## NVIDIA H100 80GB HBM3" in page
    assert "## Intel(R) Xeon(R) Processor (2 cores)" in page  # the CPU model is stated
    assert "| MJX env step | 4,096 | 200k | 10k |" in page  # best-of table
    assert "RESOURCE_EXHAUSTED" in page and "no warp here" in page
    assert "](images/bench_steps_per_s.png)" in page
    assert png.exists() and png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    table = report.format_table(report.load([src]))
    assert "MJX env step" in table and "oom" in table


def test_report_check_flags_bad_records(tmp_path, capsys):
    bad = sample_records()[:1]
    del bad[0]["physics_steps_per_s"]
    bad[0]["status"] = "weird"
    src = tmp_path / "bad.json"
    src.write_text(json.dumps(bad))
    assert report.main([str(src), "--check"]) == 1
    err = capsys.readouterr().err
    assert "physics_steps_per_s" in err and "status" in err
    good = tmp_path / "good.json"
    good.write_text(json.dumps(sample_records()))
    assert report.main([str(good), "--check"]) == 0


def test_validation_follows_the_one_record_schema():
    """``report`` checks exactly the fields the engines write (``common.RECORD_TYPES``)."""
    rec = common.base_record("mujoco", "C MuJoCo rollout, 1 thread", 4, substeps=15)
    assert set(common.REQUIRED_FIELDS) <= set(rec)
    rec.update(physics_steps_per_s=1.0, env_steps_per_s=1.0, control_steps=2, nan_count=0)
    assert report.validate_record(rec) == []
    for key in common.REQUIRED_FIELDS:
        assert f"missing {key!r}" in report.validate_record(
            {k: v for k, v in rec.items() if k != key}
        )
    assert report.validate_record({**rec, "platform": 3}) == ["'platform' should be str, got int"]
    assert report.validate_record({**rec, "compile_s": "fast"}) == [
        "'compile_s' should be a number or null"
    ]


def test_committed_results_are_valid():
    import glob

    files = sorted(glob.glob(report.RESULTS_GLOB))
    if not files:
        pytest.skip("no committed benchmark results")
    records = report.load(files)
    assert records
    for rec in records:
        assert report.validate_record(rec) == [], rec.get("source")


def test_cli_env_config_variant_is_recorded_and_labelled(tmp_path, capsys):
    out = tmp_path / "bench.json"
    argv = ["--quick", "--engines", "mujoco", "--in-process", "--platform", "cpu", "--threads", "1"]
    rc = cli.main([*argv, "--env-config", "ls_iterations=2", "--out", str(out)])
    assert rc == 0
    (rec,) = json.loads(out.read_text())
    assert_sane(rec, "mujoco", 2)
    assert rec["env_config"] == {"ls_iterations": 2}
    assert rec["label"] == "C MuJoCo rollout, 1 thread [ls_iterations=2]"
    # the override reaches the simulated model
    phys = common.make_bench_env("mujoco", None, nthread=1, ls_iterations=2).physics
    assert phys.mj_model.opt.ls_iterations == 2


def test_xla_flags_are_recorded_and_named_in_the_tables(monkeypatch):
    monkeypatch.setenv("XLA_FLAGS", "--xla_gpu_triton_gemm_any=true")
    rec = common.base_record("mjx", "MJX env step", 16)
    assert rec["xla_flags"] == "--xla_gpu_triton_gemm_any=true"
    rec.update(physics_steps_per_s=1e5, env_steps_per_s=5e3, substeps=20)
    assert "MJX env step [XLA_FLAGS=--xla_gpu_triton_gemm_any=true]" in report.format_table([rec])
    monkeypatch.delenv("XLA_FLAGS")
    plain = common.base_record("mjx", "MJX env step", 16)
    assert plain["xla_flags"] is None and "XLA_FLAGS" not in report.format_table([plain])


def test_cli_model_variant_is_named_in_the_label(tmp_path):
    from scorpion_mjx import paths

    out = tmp_path / "bench.json"
    argv = ["--quick", "--engines", "mujoco", "--in-process", "--platform", "cpu", "--threads", "1"]
    scene = str(paths.scene_path())
    assert cli.main([*argv, "--model", scene, "--out", str(out)]) == 0
    (rec,) = json.loads(out.read_text())
    assert rec["model_path"] == scene
    assert rec["label"] == f"C MuJoCo rollout, 1 thread [model={scene}]"


def test_env_config_parser_types_each_key():
    got = options.parse_env_config(
        ["ls_iterations=4", "solver_iterations= 2", "integrator=euler", "jacobian=sparse"]
    )
    assert got == {
        "ls_iterations": 4,
        "solver_iterations": 2,
        "integrator": "euler",
        "jacobian": "sparse",
    }
    # every key the CLI accepts is a real EnvConfig field, so a parsed override constructs
    from scorpion_mjx.envs import EnvConfig

    assert EnvConfig(**got).integrator == "euler"


@pytest.mark.parametrize(
    "bad",
    [
        "ls_iterations",
        "timestep=0.01",
        "ls_iterations=x",
        "ls_iterations=0",
        "integrator=implicit",
        "jacobian=4",
    ],
)
def test_cli_env_config_rejects_bad_overrides(bad, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["--quick", "--engines", "mujoco", "--env-config", bad])
    assert exc.value.code == 2
    assert "--env-config" in capsys.readouterr().err


def test_cases_the_parent_records_on_a_gpu_are_filed_under_it(tmp_path):
    """A GPU case skipped (here: no time budget left) or killed by the parent is the GPU's,
    not the host CPU's; C MuJoCo's stays the CPU's."""
    out = tmp_path / "bench.json"
    argv = ["--engines", "mjx,mujoco", "--platform", "gpu", "--num-envs", "4"]
    assert cli.main([*argv, "--threads", "1", "--time-budget", "0", "--out", str(out)]) == 0
    recs = {r["engine"]: r for r in json.loads(out.read_text())}
    assert recs["mjx"]["status"] == "skipped" and recs["mjx"]["platform"] == "gpu"
    assert recs["mjx"]["device"] == "gpu"
    assert recs["mujoco"]["status"] == "skipped" and recs["mujoco"]["platform"] == "cpu"


def test_only_warp_cases_need_warp(monkeypatch):
    """PPO on Warp needs Warp like the Warp engines; other engines never do, whatever
    --ppo-backend says."""
    real = importlib.util.find_spec
    monkeypatch.setattr(
        E.importlib.util, "find_spec", lambda name, *a: None if name == "warp" else real(name, *a)
    )
    assert "NVIDIA Warp" in E.unavailable("warp") and "NVIDIA Warp" in E.unavailable("ppo", "warp")
    assert E.unavailable("mjx", "warp") is None and E.unavailable("ppo", "mjx") is None


def test_report_gives_each_gpu_host_its_own_cpu_section():
    """Two GPU hosts with the same CPU model name but different CPUs (and a 2-core VM with the
    same CPU line as one of them) get separate C MuJoCo sections, each titled by its GPU."""

    def rec(device: str, platform: str, detail: str, cores: int, engine: str) -> dict:
        return {
            "engine": engine,
            "device": device,
            "platform": platform,
            "num_envs": 16,
            "cpu_detail": detail,
            "cpu_count": cores,
        }

    xeon16, xeon2 = "Intel(R) Xeon(R) Processor (16 cores)", "Intel(R) Xeon(R) Processor (2 cores)"
    records = [
        rec("NVIDIA H100", "gpu", "model 143", 16, "warp"),
        rec(xeon16, "cpu", "model 143", 16, "mujoco"),
        rec("NVIDIA H200", "gpu", "model 207", 16, "warp"),
        rec(xeon16, "cpu", "model 207", 16, "mujoco"),
        rec(xeon2, "cpu", "model 207", 2, "mujoco"),
    ]
    groups = report.by_device(records)
    assert sorted(groups) == sorted(
        [
            "NVIDIA H100",
            "NVIDIA H200",
            xeon2,
            f"{xeon16}, host of the NVIDIA H100 runs",
            f"{xeon16}, host of the NVIDIA H200 runs",
        ]
    )
    assert groups[f"{xeon16}, host of the NVIDIA H100 runs"][0]["cpu_detail"] == "model 143"


def test_report_names_every_host_cpu_a_gpu_section_ran_beside():
    """One GPU kind is lent on several hosts: its section names each host CPU, not the first."""
    records = [
        {"engine": "warp", "device": "NVIDIA H100", "platform": "gpu", "num_envs": 16,
         "cpu_model": "Xeon", "cpu_count": 16, "cpu_detail": detail, "substeps": 15,
         "physics_steps_per_s": 1.0e6, "env_steps_per_s": 1.0e6 / 15, "status": "ok"}
        for detail in ("family 6 model 143", "family 6 model 207")
    ]  # fmt: skip
    text = report.render_markdown(records, plot_rel=None)
    assert "family 6 model 143 / family 6 model 207" in text


def test_warp_only_overrides_are_left_out_of_other_engines():
    """One run can time a Warp variant beside C MuJoCo: the C MuJoCo case runs (and is
    labelled) without the Warp-only key, keeping the others."""
    rec = E.run_case(
        {
            "engine": "mujoco",
            "num_envs": 2,
            "control_steps": 1,
            "threads": 1,
            "min_time_s": 0.0,
            "env_config": {"substep_fusion": 15, "ls_iterations": 3},
        }
    )
    assert rec["status"] == "ok", rec.get("message")
    assert rec["env_config"] == {"ls_iterations": 3}
    assert "substep_fusion" not in rec["label"]
    assert set(E.WARP_ONLY_ENV_CONFIG) >= {"substep_fusion", "warp_naconmax", "warp_njmax"}


def test_report_names_versions_that_differ_on_one_device():
    """Runs on one machine before and after a MuJoCo release keep apart in the tables: the
    labels name the version that differs, and the section lists both."""

    def rec(mujoco: str, mjx: str, rate: float, label: str | None = None) -> dict:
        r = {
            "engine": "mujoco",
            "device": "cpu (2 cores)",
            "platform": "cpu",
            "num_envs": 32,
            "status": "ok",
            "physics_steps_per_s": rate,
            "env_steps_per_s": rate / 15,
            "versions": {"jax": "0.10.2", "mujoco": mujoco, "mujoco-mjx": mjx},
        }
        return dict(r, label=label) if label else r

    old, new = rec("4.0.1", "3.17.0", 30e3), rec("4.1.0", "4.1.0", 20e3)
    variant = rec("4.1.0", "4.1.0", 10e3, label="C MuJoCo [ls_iterations=8]")
    labelled = report.label_versions([old, new, variant])
    labels = [report._label(r) for r in labelled]
    assert labels == [
        "mujoco [mujoco 4.0.1]",
        "mujoco [mujoco 4.1.0]",
        "C MuJoCo [ls_iterations=8] [mujoco 4.1.0]",
    ]
    assert len(report.summary_rows(labelled)) == 3  # without the tags the two would share a row
    assert len(report.summary_rows([old, new])) == 1
    assert "mujoco 4.0.1 / 4.1.0, mujoco-mjx 3.17.0 / 4.1.0" in report._versions(labelled)
    assert "label" not in old  # the records themselves are left as they were
    # one version everywhere: labels unchanged
    same = report.label_versions([new, rec("4.1.0", "4.1.0", 5e3)])
    assert [report._label(r) for r in same] == ["mujoco", "mujoco"]


def test_committed_benchmarks_page_is_fresh(tmp_path):
    """docs/benchmarks.md is generated from docs/benchmarks/*.json; regenerate it with
    ``python -m scorpion_mjx.bench.report`` after adding or changing a record."""
    if not report.DOCS_PAGE.exists():
        pytest.skip("no committed docs/benchmarks.md (not a source checkout)")
    docs = tmp_path / "docs" / "benchmarks.md"
    png = tmp_path / "docs" / "images" / "bench_steps_per_s.png"
    assert report.main(["--docs", str(docs), "--plot", str(png)]) == 0
    assert docs.read_text() == report.DOCS_PAGE.read_text(), (
        "docs/benchmarks.md is stale: run python -m scorpion_mjx.bench.report"
    )


@needs_warp
def test_warp_case_never_times_its_warm_up_call():
    """MuJoCo Warp's first call loads Warp's modules and captures the CUDA graph (5.0 s on a
    fresh H200: a rate of 982k physics steps/s against 3.68M later), so unlike an XLA engine's
    long warm-up it is never the measurement: the rate comes from later calls."""
    rec = quick_case("warp", env_config={"substep_fusion": 15})
    assert rec["status"] == "ok", rec.get("error")
    assert rec["substep_fusion"] == 15
    assert rec["timed_calls"] >= 1
    assert rec["run_s"] != rec["warmup_s"]
    assert rec["nan_count"] == 0
