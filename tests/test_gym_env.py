"""Gymnasium env: registration, API (terminated vs truncated, seeding, spaces), check_env,
and rgb_array rendering (in a subprocess with a headless GL backend)."""

from __future__ import annotations

import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import scorpion_mjx  # noqa: E402,F401 - registers the env id
from scorpion_mjx import task  # noqa: E402
from scorpion_mjx.paths import scene_path  # noqa: E402

ENV_ID = "scorpion_mjx/ScorpionNav-v0"
STANDIN = Path(__file__).parent / "assets" / "standin_scene.xml"
MODEL = scene_path() if scene_path().exists() else STANDIN


def make(**kw):
    return gym.make(ENV_ID, model_path=str(MODEL), **kw)


def test_registered_with_time_limit():
    assert ENV_ID in gym.registry
    assert gym.registry[ENV_ID].max_episode_steps == task.TaskConfig().episode_steps
    env = make()
    assert env.spec.max_episode_steps == 500
    assert env.observation_space.shape == (5,)
    assert env.observation_space.dtype == np.float32
    assert env.action_space.shape == (3,)
    assert np.all(env.action_space.low == -1) and np.all(env.action_space.high == 1)
    env.close()


def test_check_env_passes():
    from gymnasium.utils.env_checker import check_env

    env = make()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no checker warnings either
        check_env(env.unwrapped, skip_render_check=True)
    env.close()


@pytest.mark.parametrize("kind", task.OBSERVATION_KINDS)
def test_every_observation_kind_passes_check_env(kind):
    from gymnasium.utils.env_checker import check_env

    env = make(task_config={"observation": kind})
    assert env.observation_space.shape == (task.TaskConfig(observation=kind).observation_size,)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_seeding_and_truncation():
    env = make()
    o1, i1 = env.reset(seed=5)
    o2, _ = env.reset(seed=5)
    np.testing.assert_array_equal(o1, o2)
    assert o1.dtype == np.float32
    assert env.observation_space.contains(o1)
    o3, _ = env.reset(seed=6)
    assert not np.allclose(o1, o3)
    env.action_space.seed(0)
    steps, total = 0, 0.0
    while True:
        obs, r, terminated, truncated, info = env.step(env.action_space.sample())
        steps += 1
        total += r
        assert env.observation_space.contains(obs) and obs.dtype == np.float32
        assert r == pytest.approx(-2e-3 * info["distance_cm"])
        assert isinstance(info["is_success"], bool)
        if terminated or truncated:
            break
    assert steps == 500 and truncated and not terminated
    env.close()


def test_reset_options():
    env = make()
    obs, info = env.reset(
        seed=0, options={"start_xy_cm": (50, 0), "yaw": 0.0, "target_cm": (0, 50)}
    )
    np.testing.assert_allclose(obs[:2], [0.5, -0.5])
    assert info["distance_cm"] == pytest.approx(np.hypot(50, 50))
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"bogus": 1})
    env.close()


def test_flip_terminates_not_truncates():
    import mujoco

    env = make()
    env.reset(seed=0)
    sim = env.unwrapped.sim
    a = sim.base_qpos_adr
    sim.data.qpos[a + 3 : a + 7] = [0, 1, 0, 0]
    sim.data.qpos[a + 2] += 0.3
    mujoco.mj_forward(sim.model, sim.data)
    obs, r, terminated, truncated, info = env.step(np.zeros(3, np.float32))
    assert terminated and not truncated and r < -1.0
    env.close()


def test_wrong_action_shape_names_the_action_space():
    env = make()
    env.reset(seed=0)
    for bad in (np.zeros(2), np.zeros((1, 3)), [0.0, 0.0, 0.0, 0.0]):
        with pytest.raises(ValueError, match=r"does not fit the action space Box\(-1\.0, 1\.0"):
            env.step(bad)
    with pytest.raises(ValueError, match="not numeric; expected an array in Box"):
        env.step(["left", "right", "tail"])
    env.step(np.zeros(3))  # the env still steps after refusing
    env.close()


def test_non_finite_action_entries_warn_once_per_env():
    env = make()
    env.reset(seed=0)
    with pytest.warns(RuntimeWarning, match="non-finite entries; they count as 0") as record:
        _, _, _, _, info = env.step(np.array([np.nan, 0.0, np.inf]))
        assert info["bad_action_entries"] == 2
        _, _, _, _, info = env.step(np.array([np.nan, 0.0, 0.0]))
        assert info["bad_action_entries"] == 1
    assert len([w for w in record if w.category is RuntimeWarning]) == 1
    env.close()
    other = make()
    other.reset(seed=0)
    with pytest.warns(RuntimeWarning, match="non-finite"):
        other.step(np.array([0.0, -np.inf, 0.0]))
    other.close()


def test_is_success_is_the_final_distance_inside_the_evaluation_margin():
    from scorpion_mjx.evaluation.metrics import MARGIN_CM

    env = make(max_episode_steps=5)
    for start, expected in (((0.0, 0.0), True), ((60.0, -40.0), False)):
        env.reset(seed=0, options={"start_xy_cm": start, "yaw": 0.0})
        done = False
        while not done:  # standing still: the distance stays where it started
            _, _, terminated, truncated, info = env.step(np.zeros(3, np.float32))
            done = terminated or truncated
        assert truncated and info["is_success"] is expected, info
        assert (info["distance_cm"] <= MARGIN_CM) is expected
    env.close()


RENDER_TWICE = f"""
import gymnasium as gym, scorpion_mjx
env = gym.make("{ENV_ID}", model_path={str(MODEL)!r}, render_mode="rgb_array",
               width=64, height=48)
env.reset(seed=0)
for attempt in range(2):
    try:
        img = env.render()
        print("rendered", img.shape, img.dtype, flush=True)
    except RuntimeError as exc:
        print("error", exc, flush=True)
env.close()
print("exit")
"""


def _render_twice(env: dict[str, str], prelude: str = "") -> list[str]:
    p = subprocess.run(
        [sys.executable, "-c", prelude + RENDER_TWICE],
        env=env,
        capture_output=True,
        text=True,
        timeout=240,
    )
    assert p.returncode == 0, f"exit {p.returncode}: {p.stdout[-1000:]} {p.stderr[-2000:]}"
    lines = [ln for ln in p.stdout.splitlines() if ln.startswith(("rendered", "error"))]
    assert len(lines) == 2 and "exit" in p.stdout, p.stdout
    return lines


def _headless_env() -> dict[str, str]:
    return {
        k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY")
    }


def test_render_without_mujoco_gl_picks_a_headless_backend_or_fails_the_same_way_twice():
    """No MUJOCO_GL and no display: EGL or OSMesa by itself; where neither works, the same
    clear error on every attempt, and the process lives on."""
    first, second = _render_twice(_headless_env())
    if first.startswith("rendered"):
        assert first == second == "rendered (48, 64, 3) uint8"
    else:
        assert first == second and "no headless OpenGL backend works" in first


def test_a_failed_renderer_is_not_retried():
    """The abort of mujoco 4.1: a second MjrContext after one failed without a GL context.
    The probe is bypassed so that the first attempt really fails inside this process."""
    env = {**_headless_env(), "MUJOCO_GL": "glfw", "DISPLAY": ":4242"}
    prelude = (
        "from scorpion_mjx.evaluation import video\n"
        "video._probed = lambda backend: (True, 'probe bypassed')\n"
    )
    first, second = _render_twice(env, prelude)
    assert first == second and first.startswith("error cannot create a MuJoCo renderer"), first


def _gl_backend() -> tuple[str | None, str]:
    from scorpion_mjx.evaluation.video import GL_BACKENDS, probe_gl_backend

    reasons = []
    for b in ([os.environ["MUJOCO_GL"]] if os.environ.get("MUJOCO_GL") else []) + list(GL_BACKENDS):
        ok, why = probe_gl_backend(b)
        if ok:
            return b, why
        reasons.append(why)
    return None, "; ".join(reasons)


@pytest.fixture(scope="module")
def gl_backend() -> str:
    backend, why = _gl_backend()
    if backend is None:
        pytest.skip(f"no headless OpenGL backend for mujoco.Renderer: {why}")
    return backend


def test_rgb_array_render(gl_backend):
    code = f"""
import gymnasium as gym, numpy as np, scorpion_mjx
from gymnasium.utils.env_checker import check_env
env = gym.make("{ENV_ID}", model_path={str(MODEL)!r}, render_mode="rgb_array",
               width=96, height=64)
env.reset(seed=0)
img = env.render()
assert img.shape == (64, 96, 3) and img.dtype == np.uint8, (img.shape, img.dtype)
assert img.std() > 1, "blank frame"
env.step(env.action_space.sample())
check_env(env.unwrapped)
env.close()
print("ok")
"""
    env = dict(os.environ, MUJOCO_GL=gl_backend)
    p = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=180
    )
    assert p.returncode == 0 and "ok" in p.stdout, p.stderr[-2000:]


def test_video_written(gl_backend, tmp_path):
    code = f"""
import numpy as np
from scorpion_mjx import task
from scorpion_mjx.evaluation.controllers import HeadingController
from scorpion_mjx.evaluation.video import record_run
cfg = task.TaskConfig()
p = record_run({str(MODEL)!r}, cfg, HeadingController(cfg), (30.0, 20.0), 0.5,
               np.zeros((30, 2)), __import__("pathlib").Path({str(tmp_path)!r}) / "v",
               width=160, height=120)
print(p)
"""
    env = dict(os.environ, MUJOCO_GL=gl_backend)
    p = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=180
    )
    assert p.returncode == 0, p.stderr[-2000:]
    out = Path(p.stdout.strip().splitlines()[-1])
    assert out.suffix in (".mp4", ".gif") and out.stat().st_size > 1000
