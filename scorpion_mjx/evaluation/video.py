"""Headless video of one evaluation run (MP4 through imageio-ffmpeg, GIF as the fallback).

MuJoCo picks its OpenGL backend from ``MUJOCO_GL`` when ``mujoco`` is first imported; without
it, Linux gets GLFW, which needs a display. On a headless machine the backend must be ``egl``
(GPU/EGL) or ``osmesa`` (software). ``choose_gl_backend`` probes them in a subprocess and sets
the variable, for a process that has not imported ``mujoco`` yet (``evaluate.py --video``).
:func:`make_renderer` serves one that has (the Gymnasium env): on a headless Linux without
``MUJOCO_GL`` it probes the same way and makes the renderer's context with the first backend
that works. A renderer that cannot be made fails with one clear error, and every later
attempt in the process fails with the same error without calling into MuJoCo again: a second
``MjrContext`` after a failed one aborts the process (``__cxa_guard_acquire detected recursive
initialization``, mujoco 4.1).
"""

from __future__ import annotations

import contextlib
import functools
import os
import subprocess
import sys
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

GL_BACKENDS: tuple[str, ...] = ("egl", "osmesa")

_PROBE = """
import mujoco
xml = '<mujoco><worldbody><geom type="box" size="1 1 1"/></worldbody></mujoco>'
m = mujoco.MjModel.from_xml_string(xml)
d = mujoco.MjData(m)
r = mujoco.Renderer(m, 16, 16)
mujoco.mj_forward(m, d)
r.update_scene(d)
r.render()
r.close()
"""


def probe_gl_backend(backend: str, timeout: float = 60.0) -> tuple[bool, str]:
    """Whether ``mujoco.Renderer`` works with ``MUJOCO_GL=backend`` (in a subprocess)."""
    env = dict(os.environ, MUJOCO_GL=backend)
    if backend == "osmesa":
        env.setdefault("PYOPENGL_PLATFORM", "osmesa")
    try:
        p = subprocess.run(
            [sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, timeout=timeout
        )
    except subprocess.TimeoutExpired:
        return False, f"MUJOCO_GL={backend}: probe timed out"
    if p.returncode == 0:
        return True, f"MUJOCO_GL={backend} works"
    last = (p.stderr.strip().splitlines() or ["failed"])[-1]
    return False, f"MUJOCO_GL={backend}: {last}"


def choose_gl_backend() -> tuple[str | None, str]:
    """Check a preset ``MUJOCO_GL``; else set the first of egl, osmesa that renders.

    Returns (backend or None, reason). Call before ``mujoco`` is imported in this process.
    """
    preset = os.environ.get("MUJOCO_GL")
    if preset:
        ok, why = probe_gl_backend(preset)
        return (preset, why) if ok else (None, f"preset {why}")
    backend, why = choose_headless_backend()
    if backend is not None:
        os.environ["MUJOCO_GL"] = backend
        if backend == "osmesa":
            os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
    return backend, why


#: Set once a renderer could not be made: later attempts raise it again (see the docstring).
_RENDER_ERROR: str | None = None
#: Modules holding each backend's ``GLContext`` in the mujoco package.
_CONTEXT_MODULES = {"egl": "mujoco.egl", "osmesa": "mujoco.osmesa", "glfw": "mujoco.glfw"}


def needs_headless_backend(environ: Any = None) -> bool:
    """Linux without ``MUJOCO_GL`` and without a display: GLFW (MuJoCo's default) cannot work."""
    environ = os.environ if environ is None else environ
    return (
        sys.platform.startswith("linux")
        and not environ.get("MUJOCO_GL")
        and not environ.get("DISPLAY")
        and not environ.get("WAYLAND_DISPLAY")
    )


def _render_error(why: str) -> RuntimeError:
    global _RENDER_ERROR
    _RENDER_ERROR = (
        f"cannot create a MuJoCo renderer: {why.rstrip('.')}. On a headless machine install "
        "EGL (a GPU driver, or Mesa's libegl1) or OSMesa (libosmesa6), or set MUJOCO_GL=egl "
        "or osmesa before starting Python"
    )
    return RuntimeError(_RENDER_ERROR)


def _context_class(backend: str) -> Any:
    import importlib

    return importlib.import_module(_CONTEXT_MODULES[backend]).GLContext


def make_renderer(model: Any, width: int, height: int) -> Any:
    """A ``mujoco.Renderer``, with a headless backend chosen where MuJoCo's default can't work.

    ``MUJOCO_GL`` set: that backend, probed first in a subprocess. Unset on a headless Linux:
    the first of :data:`GL_BACKENDS` that renders in a subprocess. Otherwise MuJoCo's default.
    """
    if _RENDER_ERROR is not None:
        raise RuntimeError(_RENDER_ERROR)
    import mujoco

    backend = os.environ.get("MUJOCO_GL", "").strip().lower() or None
    if needs_headless_backend():
        backend, why = _probed_headless_backend()
        if backend is None:
            raise _render_error(why)
    elif backend is not None:
        ok, why = _probed(backend)
        if not ok:
            raise _render_error(why)
    try:
        cls = _context_class(backend) if backend in _CONTEXT_MODULES else None
    except Exception as exc:  # noqa: BLE001 - e.g. PyOpenGL already set up for another platform
        raise _render_error(f"MUJOCO_GL={backend}: {type(exc).__name__}: {exc}") from exc
    try:
        with _renderer_context_class(cls):
            return mujoco.Renderer(model, height=height, width=width)
    except ValueError:
        raise  # a size larger than the model's offscreen buffer: not a GL failure
    except Exception as exc:  # noqa: BLE001 - any GL failure gets the same advice
        raise _render_error(f"{type(exc).__name__}: {exc}") from exc


@functools.cache
def _probed(backend: str) -> tuple[bool, str]:
    return probe_gl_backend(backend)


@functools.cache
def _probed_headless_backend() -> tuple[str | None, str]:
    return choose_headless_backend()


def choose_headless_backend() -> tuple[str | None, str]:
    """The first of :data:`GL_BACKENDS` that renders (probed in subprocesses), and why."""
    reasons = []
    for b in GL_BACKENDS:
        ok, why = probe_gl_backend(b)
        if ok:
            return b, why
        reasons.append(why)
    return None, "no headless OpenGL backend works: " + "; ".join(reasons)


_SWAP_LOCK = threading.Lock()


@contextlib.contextmanager
def _renderer_context_class(cls: Any) -> Iterator[None]:
    """Makes ``mujoco.Renderer`` create its GL context from ``cls`` (None: leave it alone).

    The renderer reads ``GLContext`` from its ``gl_context`` module when it is constructed
    (mujoco 4.1): it is swapped in for that call only, under a lock.
    """
    if cls is None:
        yield
        return
    import mujoco

    module = getattr(sys.modules[mujoco.Renderer.__module__], "gl_context", None)
    if module is None or not hasattr(module, "GLContext"):
        raise RuntimeError("this mujoco's Renderer has no gl_context.GLContext to set")
    with _SWAP_LOCK:
        saved = module.GLContext
        module.GLContext = cls
        try:
            yield
        finally:
            module.GLContext = saved


def tracking_camera(base_body_id: int, distance: float = 1.2) -> Any:
    import mujoco

    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    cam.trackbodyid = base_body_id
    cam.distance = distance
    cam.elevation = -35.0
    cam.azimuth = 135.0
    return cam


def add_target_marker(scene: Any, target_cm: Any, radius_m: float | None = None) -> None:
    """Draw the waypoint as a translucent red disc on the floor (radius: the margin)."""
    import mujoco

    from scorpion_mjx.evaluation.metrics import MARGIN_CM

    if radius_m is None:
        radius_m = MARGIN_CM / 100.0

    if scene.ngeom >= scene.maxgeom:
        return
    x, y = np.asarray(target_cm, dtype=np.float64) / 100.0
    mujoco.mjv_initGeom(
        scene.geoms[scene.ngeom],
        int(mujoco.mjtGeom.mjGEOM_CYLINDER),
        np.array([radius_m, radius_m, 0.001]),
        np.array([x, y, 0.001]),
        np.eye(3).ravel(),
        np.array([1.0, 0.1, 0.1, 0.6], dtype=np.float32),
    )
    scene.ngeom += 1


def write_frames(frames: list[np.ndarray], path: Path, fps: float) -> Path:
    """Write an MP4 (H.264 via imageio-ffmpeg); fall back to a GIF next to it."""
    import imageio.v2 as imageio

    path = Path(path)
    try:
        with imageio.get_writer(path.with_suffix(".mp4"), fps=fps, macro_block_size=1) as w:
            for f in frames:
                w.append_data(f)
        return path.with_suffix(".mp4")
    except Exception:  # noqa: BLE001 - no ffmpeg: GIF instead
        path.with_suffix(".mp4").unlink(missing_ok=True)
        gif = path.with_suffix(".gif")
        imageio.mimsave(gif, frames[::2], duration=2.0 / fps)
        return gif


def record_run(
    model_path: Any,
    cfg: Any,
    controller: Any,
    start_xy_cm: Any,
    start_yaw: float,
    targets_cm: np.ndarray,
    path: Path,
    width: int = 480,
    height: int = 360,
    fps: float = 10.0,
    max_frames: int = 250,
    scenario: Any = None,
    still_path: Path | None = None,
    engine: str = "mujoco",
    bullet_settings: Any = None,
) -> Path:
    """Replay one run in C MuJoCo (or PyBullet, ``engine="pybullet"``: its state is mirrored
    into the env's MjData, which MuJoCo's renderer draws) and render it.

    A frame every ``stride`` control steps, with the stride chosen so that at most
    ``max_frames`` frames are rendered (software GL takes ~0.1 s a frame): a 1000-step run
    becomes 250 frames at ``fps`` = 10, i.e. 4x real time. ``scenario``: the world of the run
    (``scorpion_mjx.scenarios``; terrain is drawn, a slope is a tilted gravity and is not).
    ``still_path``: also write the middle frame there as a PNG.
    """
    stride = max(1, -(-len(targets_cm) // max_frames))
    import mujoco

    from scorpion_mjx.evaluation.mujoco_engine import make_replay_env
    from scorpion_mjx.replay import BASE_BODY

    env = make_replay_env(engine, model_path, cfg, scenario, bullet_settings)
    renderer = make_renderer(env.model, width, height)
    cam = tracking_camera(mujoco.mj_name2id(env.model, mujoco.mjtObj.mjOBJ_BODY, BASE_BODY))
    frames = []
    try:
        obs = env.reset(start_xy_cm=start_xy_cm, yaw=float(start_yaw), target_cm=targets_cm[0])
        renderer.update_scene(env.data, camera=cam)
        add_target_marker(renderer.scene, env.target_cm)
        frames.append(renderer.render().copy())
        for k in range(len(targets_cm)):
            if k and not np.array_equal(targets_cm[k], targets_cm[k - 1]):
                env.set_target(targets_cm[k])
                obs = env.observation()
            obs, _, terminated, _ = env.step(controller(obs))
            if (k + 1) % stride == 0 or terminated or k + 1 == len(targets_cm):
                renderer.update_scene(env.data, camera=cam)
                add_target_marker(renderer.scene, env.target_cm)
                frames.append(renderer.render().copy())
            if terminated:
                break
    finally:
        renderer.close()
        getattr(env, "close", lambda: None)()
    if still_path is not None:
        import imageio.v2 as imageio

        imageio.imwrite(Path(still_path).with_suffix(".png"), frames[len(frames) // 2])
    return write_frames(frames, path, fps)
