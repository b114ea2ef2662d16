"""Physics validity under random actions over the scenario range: NaN, bad-acceleration and
loop-gap counts, in C MuJoCo, MJX (JAX) or MuJoCo Warp.

    python -m scorpion_mjx.bench.validity --engine mujoco --num-envs 8 --env-steps 400
    python -m scorpion_mjx.bench.validity --engine mjx --num-envs 16384 --env-steps 1000000
    python -m scorpion_mjx.bench.validity --engine warp --terrain rough --out v.json

Every env gets its own world drawn from a domain randomization (default
``scenarios.DEFAULT_RANDOMIZATION``: friction 0.2-1.5, slopes to 15 deg in any direction,
payloads to 0.5 kg, link tolerances to 0.3 mm, some weak motors and lost feet; ``--terrain``
adds rough ground or a step field, heights drawn up to 3 cm). The MJX engines draw it with
``scenarios.domain_randomize`` (a batched model), C MuJoCo with ``scenarios.sample`` (the same
distribution, one ``MjModel`` per env). Each env starts at a random place and heading and is
driven by uniform random actions in [-1, 1]^3 held for a control step (0.1 s), the motors
scaled to ``--motor-speed`` rad/s (default the motors' rated 5, beyond the task's 3.5). Every
``--episode-steps`` control steps all envs restart with new worlds and starts.

Counted, per physics substep: non-finite state (``nan``), a "bad acceleration" (MuJoCo's own
warning ``mjWARN_BADQACC`` in C; in MJX, which has no warnings, the same test MuJoCo makes: a
non-finite or > 1e10 entry of ``qacc``), and the largest loop-closure gap (distance between
the two sites of every ``connect``). The JSON record has the fields of ``docs/benchmarks``
records (``scorpion_mjx.bench.report``) plus these counts; the committed ones are in
``docs/benchmarks/validity/`` (not the throughput tables of ``docs/benchmarks.md``). An env
whose state went bad is counted once per episode and restarted at the next episode.
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from scorpion_mjx import scenarios as sc
from scorpion_mjx import task
from scorpion_mjx.bench.common import base_record, jax_device, log, peak_memory
from scorpion_mjx.paths import scene_path

ENGINES: tuple[str, ...] = ("mujoco", "mjx", "warp")
TERRAINS: tuple[str, ...] = ("none", "rough", "steps")
#: MuJoCo's threshold for a "huge" acceleration (mjMAXVAL).
MAX_VAL = 1e10
#: Loop gap (m) at or above which an env step counts as a loop-gap violation.
GAP_LIMIT_M = 1e-3
#: Largest terrain height (cm) drawn; the variant is compiled at this height.
TERRAIN_MAX_CM = 3.0
RATED_MOTOR_SPEED = 5.0
#: Seconds between the MJX runs' progress lines (counts so far).
PROGRESS_EVERY_S = 30.0


def randomization(terrain: str = "none") -> tuple[sc.Uniform, ...]:
    """The default randomization, plus the terrain's height drawn in (0.5, 3) cm."""
    spec = tuple(sc.DEFAULT_RANDOMIZATION)
    if terrain == "rough":
        spec += (sc.Uniform(sc.Rough(build_height_cm=TERRAIN_MAX_CM), {"height_cm": (0.5, 3.0)}),)
    elif terrain == "steps":
        spec += (
            sc.Uniform(sc.StepField(build_height_cm=TERRAIN_MAX_CM), {"height_cm": (0.5, 3.0)}),
        )
    elif terrain != "none":
        raise ValueError(f"terrain={terrain!r}; expected one of {TERRAINS}")
    return spec


def base_model(model_path: str | Path, terrain: str) -> mujoco.MjModel:
    """The scene (or its terrain variant at the largest height), auto-reset off."""
    variant = {
        "none": None,
        "rough": sc.Rough(height_cm=TERRAIN_MAX_CM),
        "steps": sc.StepField(height_cm=TERRAIN_MAX_CM),
    }[terrain]
    m = sc.load_mj_model(model_path, variant)
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_AUTORESET)
    return m


class Layout:
    """What both engines need from the model: home pose, free joint, actuators, loops."""

    def __init__(self, m: mujoco.MjModel, cfg: task.TaskConfig) -> None:
        d = mujoco.MjData(m)
        key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "home")
        if key >= 0:
            mujoco.mj_resetDataKeyframe(m, d, key)
        self.home_qpos = d.qpos.copy()
        self.home_ctrl = d.ctrl.copy()
        base = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "base")
        self.base_body = int(base)
        self.qadr = int(m.jnt_qposadr[m.body_jntadr[base]])
        self.policy_ids = np.array(
            [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in task.POLICY_ACTUATORS]
        )
        self.held_ids = np.array(
            [
                i
                for i in (
                    mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n)
                    for n in task.HELD_ACTUATORS
                )
                if i >= 0
            ],
            dtype=int,
        )
        mask = (m.eq_type == mujoco.mjtEq.mjEQ_CONNECT) & (m.eq_objtype == mujoco.mjtObj.mjOBJ_SITE)
        self.site_a = m.eq_obj1id[mask].astype(int)
        self.site_b = m.eq_obj2id[mask].astype(int)
        self.substeps = int(round(cfg.control_dt / m.opt.timestep))
        self.cfg = cfg

    def start_qpos(self, uniforms: np.ndarray) -> np.ndarray:
        """(n, nq) home poses moved to random starts (task.start_pose), NumPy."""
        xy, yaw = task.start_pose(uniforms, self.cfg, np)
        q = np.repeat(self.home_qpos[None], len(uniforms), axis=0)
        a = self.qadr
        q[:, a : a + 2] = xy / 100.0
        home = self.home_qpos[a + 3 : a + 7]
        for i, y in enumerate(yaw):
            out = np.empty(4)
            mujoco.mju_mulQuat(out, task.yaw_to_quat(np.float64(y), np), home)
            q[i, a + 3 : a + 7] = out
        return q

    def controls(self, actions: np.ndarray, motor_speed: float) -> np.ndarray:
        """(n, nu) controls: motors at ``motor_speed`` x action, tail by the task, claws held."""
        ctrl = np.repeat(self.home_ctrl[None], len(actions), axis=0)
        c = task.action_to_controls(actions, self.cfg, np)
        c[:, :2] = np.clip(actions[:, :2], -1.0, 1.0) * motor_speed
        ctrl[:, self.policy_ids] = c
        if self.held_ids.size:
            ctrl[:, self.held_ids] = self.cfg.claw_hold_angle
        return ctrl


def pose_and_flags(state: Any, i: int, base_body: int, impl: str) -> dict[str, Any]:
    """Where env ``i``'s robot is at an event, to tell events apart: the base's height (m) and
    the z component of its up axis (< 0: turned over), and for MuJoCo Warp the overflow flags
    its world has raised since the episode began (e.g. HFIELD: a geom met more heightfield
    prisms than Warp collects; ITERATIONS: a solve stopped at the iteration budget)."""
    out: dict[str, Any] = {
        "base_z_m": float(np.asarray(state.xpos[i, base_body, 2])),
        "base_up_z": float(np.asarray(state.xmat[i, base_body, 2, 2])),
    }
    if impl == "warp":
        from mujoco.mjx.third_party.mujoco_warp._src.types import OverflowType

        bits = int(np.asarray(state._impl.overflow[i]).ravel()[0])
        out["overflow"] = [f.name for f in OverflowType if f.value and f.name != "ALL"
                           and bits & f.value == f.value]  # fmt: skip
    return out


def run_condition(
    m: mujoco.MjModel,
    controls: Any,
    seconds: float,
    start_xy_yaw: tuple[float, float, float] = (0.5, 0.5, 0.5),
    cfg: task.TaskConfig | None = None,
) -> dict[str, Any]:
    """One C MuJoCo run of ``m`` (a scenario already applied) from the home pose placed by
    ``start_xy_yaw`` (uniforms of ``task.start_pose``). ``controls(k)`` gives the (nu,) controls
    of control step k. Returns the bad-QACC warning count, whether the state stayed finite,
    and the largest loop gap (mm) over every substep."""
    cfg = cfg or task.TaskConfig()
    lay = Layout(m, cfg)
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_AUTORESET)
    d = mujoco.MjData(m)
    d.qpos[:] = lay.start_qpos(np.array([start_xy_yaw]))[0]
    mujoco.mj_forward(m, d)
    gap = 0.0
    warn = d.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)]
    for k in range(int(round(seconds / cfg.control_dt))):
        d.ctrl[:] = controls(k)
        for _ in range(lay.substeps):
            mujoco.mj_step(m, d)
            g = d.site_xpos[lay.site_a] - d.site_xpos[lay.site_b]
            gap = max(gap, float(np.sqrt((g * g).sum(axis=1)).max()))
        if warn.number or not np.isfinite(d.qpos).all():
            break
    finite = bool(np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all())
    return {"warnings": int(warn.number), "finite": finite, "max_loop_gap_mm": gap * 1e3}


class StopOnSignal:
    """While a stepping loop runs, SIGTERM (what ``timeout`` sends) ends it after the current
    control step, so a run cut by its time limit still writes its record, marked incomplete.
    Only around the loop: while JAX or MuJoCo Warp compiles, a Python handler would run only
    once the compile returned, so there the default stays (the process ends at once)."""

    def __init__(self) -> None:
        self.signal: str | None = None
        self._previous: Any = None

    def _on_signal(self, signum: int, frame: Any) -> None:
        self.signal = signal.Signals(signum).name

    def __enter__(self) -> StopOnSignal:
        try:
            self._previous = signal.signal(signal.SIGTERM, self._on_signal)
        except ValueError:  # not the main thread: no handler, the default stays
            self._previous = None
        return self

    def __exit__(self, *exc: Any) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGTERM, self._previous)


def _summary(rec: dict[str, Any], counts: dict[str, Any], env_steps: int, wall: float) -> None:
    rec.update(counts)
    rec["env_steps"] = int(env_steps)
    rec["physics_steps"] = int(env_steps * rec["substeps"])
    rec["run_s"] = wall
    rec["env_steps_per_s"] = env_steps / wall if wall > 0 else None
    rec["physics_steps_per_s"] = rec["physics_steps"] / wall if wall > 0 else None
    rec["timed_control_steps"] = int(env_steps / max(rec["num_envs"], 1))
    rec["valid"] = (
        counts["nan_count"] == 0
        and counts["warning_count"] == 0
        and (counts["gap_steps_over_limit"] == 0)
    )


def draw_world(
    base: mujoco.MjModel, lay: Layout, spec: tuple[sc.Uniform, ...], rng: np.random.Generator
) -> tuple[list[Any], mujoco.MjModel, mujoco.MjData]:
    """One C MuJoCo world of the benchmark: scenarios drawn from ``spec``, applied to a copy
    of ``base``, the robot at a random start (``rng`` draws the scenarios, then the start)."""
    parts = sc.sample(spec, rng)
    m = base.__copy__()
    sc.apply_to_mj_model(m, parts)
    d = mujoco.MjData(m)
    d.qpos[:] = lay.start_qpos(rng.uniform(size=(1, 3)))[0]
    mujoco.mj_forward(m, d)
    return parts, m, d


def run_mujoco(
    model_path: str | Path,
    num_envs: int,
    env_steps: int,
    episode_steps: int,
    motor_speed: float,
    terrain: str,
    seed: int,
) -> dict[str, Any]:
    """C MuJoCo: one MjModel per env (``scenarios.sample``), ``mj_step`` per substep."""
    cfg = task.TaskConfig()
    base = base_model(model_path, terrain)
    lay = Layout(base, cfg)
    spec = randomization(terrain)
    rng = np.random.default_rng(seed)
    rec = base_record("validity-mujoco", "physics validity, C MuJoCo", num_envs)
    rec.update(substeps=lay.substeps, terrain=terrain, motor_speed=motor_speed, seed=seed)
    counts = {"nan_count": 0, "warning_count": 0, "gap_steps_over_limit": 0, "max_loop_gap_mm": 0.0}
    worst: list[dict[str, Any]] = []
    steps_done = 0
    t0 = time.perf_counter()
    bad_warn = int(mujoco.mjtWarning.mjWARN_BADQACC)
    while steps_done < env_steps:
        for _ in range(num_envs):
            if steps_done >= env_steps:
                break
            parts, m, d = draw_world(base, lay, spec, rng)
            env_gap = 0.0
            failed = None
            for k in range(episode_steps):
                if steps_done >= env_steps:
                    break
                d.ctrl[:] = lay.controls(rng.uniform(-1.0, 1.0, size=(1, 3)), motor_speed)[0]
                step_gap = 0.0
                for _ in range(lay.substeps):
                    mujoco.mj_step(m, d)
                    g = d.site_xpos[lay.site_a] - d.site_xpos[lay.site_b]
                    step_gap = max(step_gap, float(np.sqrt((g * g).sum(axis=1)).max()))
                steps_done += 1
                if d.warning[bad_warn].number:
                    failed = "warning"
                elif not (np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()):
                    failed = "nan"
                if failed:
                    counts["warning_count" if failed == "warning" else "nan_count"] += 1
                    worst.append(
                        {"scenario": [p.label() for p in parts], "step": k, "what": failed}
                    )
                    break
                env_gap = max(env_gap, step_gap)
                if step_gap >= GAP_LIMIT_M:
                    counts["gap_steps_over_limit"] += 1
            counts["max_loop_gap_mm"] = max(counts["max_loop_gap_mm"], env_gap * 1e3)
            if env_gap >= GAP_LIMIT_M and len(worst) < 20:
                worst.append({"scenario": [p.label() for p in parts], "gap_mm": env_gap * 1e3})
    wall = time.perf_counter() - t0
    rec["failures"] = worst[:20]
    _summary(rec, counts, steps_done, wall)
    rec["env_steps_requested"] = int(env_steps)
    rec["complete"] = steps_done >= env_steps
    rec["peak_mem_bytes"], rec["peak_mem_kind"] = peak_memory(use_jax=False)
    return rec


def run_mjx(
    model_path: str | Path,
    num_envs: int,
    env_steps: int,
    episode_steps: int,
    motor_speed: float,
    terrain: str,
    seed: int,
    impl: str = "jax",
) -> dict[str, Any]:
    """MJX (JAX or MuJoCo Warp): a batched model from ``domain_randomize``, ``mjx.step``
    per substep in a scan that keeps each substep's worst acceleration and loop gap."""
    import jax
    import jax.numpy as jnp
    from mujoco import mjx

    from scorpion_mjx.envs.physics_mjx import warp_buffer_sizes, warp_ready_model

    cfg = task.TaskConfig()
    base = base_model(model_path, terrain)
    lay = Layout(base, cfg)
    spec = randomization(terrain)
    robot = sc.RobotIndex.of(base)
    engine = "validity-warp" if impl == "warp" else "validity-mjx"
    label = "physics validity, " + ("MuJoCo Warp" if impl == "warp" else "MJX (JAX)")
    rec = base_record(engine, label, num_envs)
    rec["device"], rec["platform"] = jax_device()
    rec.update(
        substeps=lay.substeps, terrain=terrain, motor_speed=motor_speed, seed=seed, mjx_impl=impl
    )

    t0 = time.perf_counter()
    mj = warp_ready_model(base) if impl == "warp" else base
    model = mjx.put_model(mj, impl=impl)
    warmup = None
    if impl == "warp":
        from scorpion_mjx.envs.physics_mjx import _quiet_iteration_limit

        model = _quiet_iteration_limit(model)
        sizes = warp_buffer_sizes(mj, num_envs)
        data0 = mjx.make_data(mj, impl="warp", **sizes)
        # MuJoCo Warp's modules built in parallel, as training does (envs/warp_warmup.py):
        # the heightfield kernels alone take ~1 min each on one GPU, one after another
        from types import SimpleNamespace

        from scorpion_mjx.envs import warp_warmup

        phys = SimpleNamespace(
            impl="warp", warp_sizes=sizes, warp_worlds=num_envs, model=model, mj_model=mj
        )
        warmup = warp_warmup.start(phys, log)
    else:
        data0 = mjx.make_data(model, impl=impl)
    site_a, site_b = jnp.asarray(lay.site_a), jnp.asarray(lay.site_b)

    def init(m: Any, qpos: Any) -> Any:
        d = data0.replace(qpos=jnp.asarray(qpos, data0.qpos.dtype))
        return mjx.forward(m, d)

    def substep(m: Any, d: Any) -> tuple[Any, Any]:
        d = mjx.step(m, d)
        g = d.site_xpos[site_a] - d.site_xpos[site_b]
        gap = jnp.sqrt(jnp.max(jnp.sum(g * g, axis=-1)))
        huge = ~jnp.all(jnp.isfinite(d.qacc)) | jnp.any(jnp.abs(d.qacc) > MAX_VAL)
        return d, (gap, huge)

    def control_step(m: Any, d: Any, ctrl: Any) -> tuple[Any, Any, Any, Any]:
        d = d.replace(ctrl=jnp.asarray(ctrl, d.ctrl.dtype))

        def body(c: Any, _: Any) -> tuple[Any, Any]:
            return substep(m, c)

        d, (gaps, huge) = jax.lax.scan(body, d, None, length=lay.substeps)
        finite = jnp.all(jnp.isfinite(d.qpos)) & jnp.all(jnp.isfinite(d.qvel))
        return d, jnp.max(gaps), jnp.any(huge), ~finite

    vinit = jax.jit(jax.vmap(init, in_axes=(None, 0)))
    key = jax.random.PRNGKey(seed)
    key, k0 = jax.random.split(key)
    keys = jax.random.split(k0, num_envs)
    batched, axes = sc.domain_randomize(model, keys, spec, robot)
    vstep = jax.jit(jax.vmap(control_step, in_axes=(axes, 0, 0)))
    rng = np.random.default_rng(seed)
    state = vinit(model, lay.start_qpos(rng.uniform(size=(num_envs, 3))))
    actions = rng.uniform(-1.0, 1.0, size=(num_envs, 3))
    compiled_at = time.perf_counter()
    out = vstep(batched, state, lay.controls(actions, motor_speed))
    jax.block_until_ready(out)
    rec["compile_s"] = time.perf_counter() - compiled_at
    rec["setup_s"] = compiled_at - t0
    log(f"  compiled in {rec['compile_s']:.1f}s")
    if warmup is not None:
        warmup.join()
        rec["warp_warmup"] = warmup.summary()
        log("  " + warmup.describe())

    counts = {"nan_count": 0, "warning_count": 0, "gap_steps_over_limit": 0, "max_loop_gap_mm": 0.0}
    worst: list[dict[str, Any]] = []

    def world(i: int) -> list[str]:
        """The scenarios drawn for env ``i`` this episode (its uniforms, as the batch drew them)."""
        u = np.asarray(sc.randomize.uniforms_for(spec, keys[i]))
        return [p.label() for p in sc.randomize.scenarios_from_uniforms(spec, u)]

    steps_done, k = 0, 0
    ever_bad = np.zeros(num_envs, bool)
    t0 = last_log = time.perf_counter()
    with StopOnSignal() as stop:
        while steps_done < env_steps and stop.signal is None:
            if k and k % episode_steps == 0:
                key, kr = jax.random.split(key)
                keys = jax.random.split(kr, num_envs)
                batched, _ = sc.domain_randomize(model, keys, spec, robot)
                state = vinit(model, lay.start_qpos(rng.uniform(size=(num_envs, 3))))
                ever_bad[:] = False
            actions = rng.uniform(-1.0, 1.0, size=(num_envs, 3))
            state, gap, huge, nonfinite = vstep(batched, state, lay.controls(actions, motor_speed))
            gap, huge, nonfinite = np.asarray(gap), np.asarray(huge), np.asarray(nonfinite)
            new_bad = (huge | nonfinite) & ~ever_bad
            counts["warning_count"] += int((huge & new_bad).sum())
            counts["nan_count"] += int((nonfinite & ~huge & new_bad).sum())
            ever_bad |= huge | nonfinite
            ok = ~ever_bad
            if ok.any():
                worst_gap_mm = float(gap[ok].max()) * 1e3
                counts["max_loop_gap_mm"] = max(counts["max_loop_gap_mm"], worst_gap_mm)
            over = ok & (gap >= GAP_LIMIT_M)
            counts["gap_steps_over_limit"] += int(over.sum())
            # which worlds: the first 20 events, each with its env's draws (to re-run it alone)
            for i in np.flatnonzero(new_bad | over)[: max(0, 20 - len(worst))]:
                what = "warning" if huge[i] else "nan" if nonfinite[i] else "gap"
                worst.append(
                    {"episode": k // episode_steps, "env": int(i), "step": k % episode_steps,
                     "what": what, "gap_mm": float(gap[i]) * 1e3, "scenario": world(int(i)),
                     **pose_and_flags(state, int(i), lay.base_body, impl)}
                )  # fmt: skip
                log("  event " + json.dumps(worst[-1]))  # in the log too, should the run be cut
            steps_done += num_envs
            k += 1
            if time.perf_counter() - last_log >= PROGRESS_EVERY_S:
                # the log tells how far a run got even where the process is killed outright
                last_log = time.perf_counter()
                log(
                    f"  {steps_done:,} env steps, {steps_done / (last_log - t0):,.0f}/s: "
                    f"{counts['nan_count']} NaN, {counts['warning_count']} bad QACC, "
                    f"{counts['gap_steps_over_limit']} gap steps, "
                    f"max {counts['max_loop_gap_mm']:.2f} mm"
                )
    wall = time.perf_counter() - t0
    rec["failures"] = worst
    _summary(rec, counts, steps_done, wall)
    rec["env_steps_requested"] = int(env_steps)
    rec["complete"] = steps_done >= env_steps
    if stop.signal is not None:
        rec["stopped_by"] = stop.signal
        log(f"  {stop.signal}: stopped at {steps_done:,} of {env_steps:,} env steps")
    rec["peak_mem_bytes"], rec["peak_mem_kind"] = peak_memory(use_jax=True)
    return rec


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m scorpion_mjx.bench.validity",
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--engine", choices=ENGINES, default="mujoco")
    ap.add_argument("--num-envs", type=int, default=8)
    ap.add_argument(
        "--env-steps", type=int, default=400, help="total env (control) steps over all envs"
    )
    ap.add_argument(
        "--episode-steps",
        type=int,
        default=50,
        help="control steps (0.1 s) before every env restarts with a new world",
    )
    ap.add_argument(
        "--motor-speed",
        type=float,
        default=RATED_MOTOR_SPEED,
        help="crank speed (rad/s) of a full motor action (rated 5; the task's 3.5)",
    )
    ap.add_argument("--terrain", choices=TERRAINS, default="none")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--model", default=None, help="MJCF scene (default models/mjcf/scene.xml)")
    ap.add_argument("--out", default=None, help="write the record (a JSON list) to this file")
    ap.add_argument("--note", default="", help="free text stored in the record")
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    for name in ("num_envs", "env_steps", "episode_steps"):
        if getattr(args, name) < 1:
            print(f"--{name.replace('_', '-')} must be >= 1", file=sys.stderr)
            return 2
    if not 0 < args.motor_speed <= 10:
        print("--motor-speed must be in (0, 10] rad/s", file=sys.stderr)
        return 2
    model_path = Path(args.model) if args.model else scene_path()
    if not model_path.exists():
        print(f"model file not found: {model_path}", file=sys.stderr)
        return 2
    common = dict(
        model_path=model_path,
        num_envs=args.num_envs,
        env_steps=args.env_steps,
        episode_steps=args.episode_steps,
        motor_speed=args.motor_speed,
        terrain=args.terrain,
        seed=args.seed,
    )
    log(
        f"validity: engine {args.engine}, {args.num_envs} envs, {args.env_steps} env steps, "
        f"terrain {args.terrain}, motors {args.motor_speed} rad/s"
    )
    if args.engine == "mujoco":
        rec = run_mujoco(**common)
    else:
        rec = run_mjx(**common, impl="warp" if args.engine == "warp" else "jax")
    rec["note"] = args.note
    rec["model_path"] = str(model_path)
    rec["argv"] = list(argv) if argv is not None else sys.argv[1:]
    keys = (
        "env_steps",
        "complete",
        "nan_count",
        "warning_count",
        "gap_steps_over_limit",
        "max_loop_gap_mm",
        "physics_steps_per_s",
    )
    print(json.dumps({k: rec[k] for k in keys}))
    if args.out:
        Path(args.out).write_text(json.dumps([rec], indent=1) + "\n")
        log(f"wrote {args.out}")
    # a run stopped short checked fewer env steps than asked: not a pass
    return 0 if rec["valid"] and rec["complete"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
