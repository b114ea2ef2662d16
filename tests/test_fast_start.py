"""Two levers on a GPU run's cold start, checked on the CPU: MuJoCo Warp's modules built in a
background thread while JAX compiles, and XLA's GPU autotuning off when asked."""

from __future__ import annotations

import importlib.util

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
    w = WarpWarmup(m, sizes, print, device="cpu").start()
    w.join(timeout=600)
    assert w.error is None and w.seconds is not None and w.seconds > 0
    assert "built in the background" in w.describe()
    broken = WarpWarmup(m, sizes, print, device="no-such-device").start()
    broken.join(timeout=60)
    assert broken.error and "failed" in broken.describe()  # reported, not raised
