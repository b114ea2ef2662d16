"""Two levers on a GPU run's cold start, checked on the CPU: MuJoCo Warp's modules built in a
background thread while JAX compiles, and XLA's GPU autotuning off when asked."""

from __future__ import annotations

import importlib.util
import threading
import time

import pytest

from scorpion_mjx.training.xla_flags import AUTOTUNE_FLAG, apply_training_defaults

needs_warp = pytest.mark.skipif(
    importlib.util.find_spec("warp") is None, reason="needs warp-lang (pip install -e '.[warp]')"
)


def test_autotuning_is_off_only_when_asked():
    env = {}
    assert "on (XLA's default" in apply_training_defaults(env) and "XLA_FLAGS" not in env
    env = {"SCORPION_MJX_XLA_AUTOTUNE": "0", "XLA_FLAGS": "--xla_dump_to=/tmp/x"}
    assert "off" in apply_training_defaults(env)
    assert env["XLA_FLAGS"] == f"--xla_dump_to=/tmp/x {AUTOTUNE_FLAG}=0"
    env = {"SCORPION_MJX_XLA_AUTOTUNE": "0", "XLA_FLAGS": f"{AUTOTUNE_FLAG}=4"}  # the user's
    assert "as XLA_FLAGS sets it" in apply_training_defaults(env)
    assert env["XLA_FLAGS"] == f"{AUTOTUNE_FLAG}=4"


def test_no_warmup_for_the_jax_implementation_or_without_physics():
    from scorpion_mjx.envs import warp_warmup

    class JaxPhysics:
        impl = "jax"

    assert warp_warmup.start(JaxPhysics()) is None
    assert warp_warmup.start(None) is None


@needs_warp
def test_the_warmup_steps_one_world_of_the_model_with_mujoco_warp():
    """On the CPU device (CI has no GPU): the thread builds the model's modules and steps."""
    import mujoco

    from scorpion_mjx.envs.physics_mjx import warp_capacities, warp_ready_model
    from scorpion_mjx.envs.warp_warmup import WarpWarmup
    from scorpion_mjx.paths import scene_path

    m = mujoco.MjModel.from_xml_path(str(scene_path()))
    ncon, rows = warp_capacities(warp_ready_model(m))
    sizes = {"naconmax": ncon * 4, "njmax": rows, "worlds": 4}
    w = WarpWarmup(m, sizes, print, device="cpu", workers=2).start()
    w.join(timeout=600)
    assert w.error is None and w.seconds is not None and w.seconds > 0
    assert "built in the background" in w.describe()
    summary = w.summary()
    assert summary["modules_found"] > 20 and summary["build_errors"] == []
    one_step = WarpWarmup(m, sizes, print, device="cpu", mode="step").start()
    one_step.join(timeout=600)
    assert one_step.error is None and "(one step)" in one_step.describe()
    broken = WarpWarmup(m, sizes, print, device="no-such-device").start()
    broken.join(timeout=60)
    assert broken.error and "failed" in broken.describe()  # reported, not raised


class FakeModule:
    """Warp's Module as far as ModuleBuilds sees it: ``load`` builds once per variant (slowly)
    and returns an exec; ``launch`` calls it the way ``wp.launch`` does."""

    builds: list = []

    def __init__(self, name, fail=False):
        self.name, self.fail, self.execs = name, fail, {}

    def load(self, device, block_dim=None):
        key = (device, block_dim)
        if key not in self.execs:
            time.sleep(0.05)
            if self.fail:
                raise RuntimeError("nvrtc said no")
            FakeModule.builds.append((self.name, threading.get_ident()))
            self.execs[key] = f"exec:{self.name}"
        return self.execs[key]


def launch(module, block_dim=None):  # named as Warp's, whose loads the dry run skips
    return module.load("cuda:0", block_dim)


def query(module):  # any other caller (an occupancy query) gets a real load
    return module.load("cuda:0")


def test_module_builds_dry_run_records_launches_and_builds_each_module_once_in_parallel():
    from scorpion_mjx.envs.warp_module_builds import ModuleBuilds

    FakeModule.builds = []
    mods = [FakeModule(f"m{i}") for i in range(6)]
    other = FakeModule("queried")
    original = FakeModule.__dict__["load"]
    seen_in_dry_run = []

    def step():
        for i, m in enumerate(mods):
            seen_in_dry_run.append(launch(m, block_dim=64 if i == 0 else None))
        launch(mods[1])  # asked twice: recorded once
        assert query(other) == "exec:queried"

    with ModuleBuilds(FakeModule) as builds:
        assert FakeModule.__dict__["load"] is not original
        assert builds.dry_run(step) == 6 and builds.modules == 6
        assert seen_in_dry_run == [None] * 6
        assert FakeModule.builds == [("queried", threading.get_ident())]
        assert [m.name for m, _, _ in builds.recorded] == [f"m{i}" for i in range(6)]
        assert builds.recorded[0][2] == 64
        builds.add(mods[2], "cuda:0", None)  # already recorded: no second entry
        builds.add(extra := FakeModule("added"), "cuda:0", 128)
        assert builds.modules == 7 and builds.recorded[-1] == (extra, "cuda:0", 128)
        builds.build(workers=3)
    assert ("cuda:0", 128) in extra.execs
    FakeModule.builds = [b for b in FakeModule.builds if b[0] != "added"]
    assert FakeModule.__dict__["load"] is original  # the patch is gone
    built = [name for name, _ in FakeModule.builds if name.startswith("m")]
    assert sorted(built) == [f"m{i}" for i in range(6)]  # each once
    assert len({tid for name, tid in FakeModule.builds if name.startswith("m")}) > 1
    assert (("cuda:0", 64) in mods[0].execs) and builds.errors == []
    assert sorted(n for n, _ in builds.built if n.startswith("m")) == [f"m{i}" for i in range(6)]
    assert all(t >= 0.04 for _, t in builds.built)  # each fake build sleeps 0.05 s
    assert launch(mods[0], 64) == "exec:m0" and len(FakeModule.builds) == 7  # nothing rebuilt
    got = []  # after the block, another thread's launch loads as plain Warp would
    t = threading.Thread(target=lambda: got.append(launch(FakeModule("elsewhere"))))
    t.start()
    t.join()
    assert got == ["exec:elsewhere"]


def test_module_builds_hold_another_threads_loads_until_the_whole_build_is_done():
    """Any module, not just its own: a rebuild under a captured CUDA graph breaks the graph."""
    from scorpion_mjx.envs.warp_module_builds import ModuleBuilds

    FakeModule.builds = []
    mods = [FakeModule(f"w{i}") for i in range(4)]
    unrelated = FakeModule("not-in-the-dry-run")
    results = []
    with ModuleBuilds(FakeModule) as builds:
        builds.dry_run(lambda: [launch(m) for m in mods])

        def program():  # the JAX program: w3, then a module the dry run never saw
            results.append(launch(mods[3]))
            results.append((launch(unrelated), len(FakeModule.builds)))

        t = threading.Thread(target=program)
        t.start()
        builds.build(workers=1)  # w0 first; the program launched w3, queued last
        time.sleep(0.1)
        assert t.is_alive() and results == []  # still held: the block has not ended
    t.join(timeout=10)
    assert results == ["exec:w3", ("exec:not-in-the-dry-run", 5)]
    names = [n for n, _ in FakeModule.builds]
    assert names[:4] == ["w0", "w1", "w2", "w3"] and names.count("w3") == 1  # by the pool, once
    assert builds.waits == 1 and builds.waited_s > 0.2


def test_a_stuck_pool_holds_the_program_once_then_never_again():
    from scorpion_mjx.envs.warp_module_builds import ModuleBuilds

    mods = [FakeModule(f"s{i}") for i in range(3)]
    got = []
    with ModuleBuilds(FakeModule, wait_limit_s=0.2) as builds:
        builds.dry_run(lambda: [launch(m) for m in mods])
        # no build() call: the pool is "stuck"; the program's three launches go on

        def program():
            t = time.monotonic()
            got.extend(launch(m) for m in mods)
            got.append(time.monotonic() - t)

        t = threading.Thread(target=program)
        t.start()
        t.join(timeout=10)
        assert not t.is_alive()
    assert got[:3] == ["exec:s0", "exec:s1", "exec:s2"]
    assert builds.gave_up and builds.waits == 1 and 0.2 <= got[3] < 0.6


def test_module_builds_keep_a_failed_build_as_an_error_and_release_its_waiters():
    from scorpion_mjx.envs.warp_module_builds import ModuleBuilds

    bad, good = FakeModule("bad", fail=True), FakeModule("good")
    with ModuleBuilds(FakeModule) as builds:
        builds.dry_run(lambda: (launch(bad), launch(good)))
        builds.build(workers=2)
    assert len(builds.errors) == 1 and "bad: nvrtc said no" in builds.errors[0]
    assert good.execs and not bad.execs
    with pytest.raises(RuntimeError, match="nvrtc"):  # the launch still reports it
        launch(bad)


def test_module_builds_dry_run_restores_the_thread_when_the_function_raises():
    from scorpion_mjx.envs.warp_module_builds import ModuleBuilds

    m = FakeModule("after")

    def boom():
        raise ValueError("dry run broke")

    with ModuleBuilds(FakeModule) as builds:
        with pytest.raises(ValueError, match="dry run broke"):
            builds.dry_run(boom)
        assert launch(m) == "exec:after"  # this thread loads for real again


def test_build_workers_reads_the_environment_and_refuses_nonsense(monkeypatch):
    from scorpion_mjx.envs.warp_warmup import build_workers

    monkeypatch.setenv("SCORPION_MJX_WARP_BUILD_WORKERS", "5")
    assert build_workers() == 5
    monkeypatch.setenv("SCORPION_MJX_WARP_BUILD_WORKERS", "many")
    with pytest.raises(ValueError, match="whole number"):
        build_workers()
    monkeypatch.delenv("SCORPION_MJX_WARP_BUILD_WORKERS")
    assert build_workers() >= 2


def test_warmup_mode_is_read_checked_and_off_means_none(monkeypatch):
    from scorpion_mjx.envs import warp_warmup

    class WarpPhysics:
        impl = "warp"

    monkeypatch.delenv("SCORPION_MJX_WARP_WARMUP", raising=False)
    assert warp_warmup.warmup_mode() == "parallel"
    monkeypatch.setenv("SCORPION_MJX_WARP_WARMUP", "Step")
    assert warp_warmup.warmup_mode() == "step"
    monkeypatch.setenv("SCORPION_MJX_WARP_WARMUP", "off")
    assert warp_warmup.start(WarpPhysics()) is None  # before Warp is even asked
    monkeypatch.setenv("SCORPION_MJX_WARP_WARMUP", "fast")
    with pytest.raises(ValueError, match="parallel, step, off"):
        warp_warmup.start(WarpPhysics())
    with pytest.raises(ValueError, match="'parallel' or 'step'"):
        warp_warmup.WarpWarmup(None, {}, print, mode="off")


def test_scalar_options_keep_the_plain_numbers_the_warp_kernels_are_specialised_to():
    """The physics narrows warn_overflow on its MJX model; the warm-up's model must match it or
    it builds a solver kernel the program never uses (seen on one H100, 2026-12-22)."""
    import dataclasses
    import enum

    import numpy as np

    from scorpion_mjx.envs.warp_warmup import scalar_options

    class Mode(enum.IntEnum):
        A = 1

    @dataclasses.dataclass
    class Opt:
        warn_overflow: int = 6655
        run_qacc_smooth: bool = True
        iterations: np.int32 = dataclasses.field(default_factory=lambda: np.int32(6))
        graph_mode: Mode = Mode.A
        tolerance: np.ndarray = dataclasses.field(default_factory=lambda: np.ones(1))

    out = scalar_options(Opt())
    assert out == {"warn_overflow": 6655, "run_qacc_smooth": True, "iterations": 6}
    assert type(out["iterations"]) is int
    assert scalar_options(None) == {} and scalar_options(object()) == {}
