"""``run_evaluation``: run the paper's protocols for one controller and write the results.

Outputs (in ``out_dir``): PNG plots, an optional video, and ``report.json``, written last and
atomically (a temporary file, then ``os.replace``), so a ``report.json`` only ever describes a
finished evaluation.
"""

from __future__ import annotations

import datetime
import json
import math
import os
import platform
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from scorpion_mjx import task
from scorpion_mjx.evaluation import metrics, mujoco_engine, protocols

REPORT_NAME = "report.json"
#: The gaits of ``bullet_replay.gait_check``, in print order.
GAIT_NAMES: tuple[str, ...] = ("walk", "turn")
CONTROLLERS: tuple[str, ...] = ("policy", "heading")


class EvaluationError(RuntimeError):
    """A problem the user can fix (bad policy, unwritable output, ...): one clear line."""


# ----------------------------------------------------------------------------- controllers
def default_policy_path() -> Path:
    from scorpion_mjx.paths import models_dir

    return models_dir() / "policies" / "scorpion_ppo.npz"


def load_policy(path: str | os.PathLike) -> tuple[Any, task.TaskConfig]:
    """Load a NumPy policy and the task config it was trained on; check they fit the task."""
    try:
        from scorpion_mjx.policy import Policy, PolicyFileError
    except ImportError as exc:  # pragma: no cover - policy.py is part of the package
        raise EvaluationError(f"cannot import scorpion_mjx.policy: {exc}") from exc
    try:
        policy = Policy.load(path)
    except PolicyFileError as exc:
        raise EvaluationError(str(exc)) from exc
    except Exception as exc:  # noqa: BLE001 - any unreadable file is the same user error
        raise EvaluationError(f"cannot load policy {path}: {type(exc).__name__}: {exc}") from exc
    meta = dict(getattr(policy, "metadata", {}) or {})
    task_dict = meta.get("task_config", meta.get("task"))
    try:
        cfg = task.TaskConfig.from_dict(dict(task_dict)) if task_dict else task.TaskConfig()
    except (TypeError, ValueError) as exc:
        raise EvaluationError(f"{path}: task config in the metadata is not usable: {exc}") from exc
    check_controller(policy, cfg, str(path))
    return policy, cfg


def check_controller(controller: Any, cfg: task.TaskConfig, name: str) -> None:
    """The controller must map one observation (and a batch) to finite actions of size 3."""
    for shape in ((cfg.observation_size,), (2, cfg.observation_size)):
        try:
            a = np.asarray(controller(np.zeros(shape)), dtype=np.float64)
        except Exception as exc:  # noqa: BLE001
            raise EvaluationError(
                f"{name} does not fit the task (observation '{cfg.observation}', size "
                f"{cfg.observation_size}): {type(exc).__name__}: {exc}"
            ) from exc
        want = shape[:-1] + (cfg.action_size,)
        if a.shape != want:
            raise EvaluationError(
                f"{name} returns actions of shape {a.shape} for observations of shape {shape}; "
                f"expected {want} (M_L, M_R, T)"
            )
        if not np.all(np.isfinite(a)):
            raise EvaluationError(f"{name} returns non-finite actions")


def make_controller(
    kind: str, policy_path: str | os.PathLike | None = None
) -> tuple[Any, task.TaskConfig, dict[str, Any]]:
    """(controller, task config, description) for ``kind`` in CONTROLLERS."""
    from scorpion_mjx.evaluation.controllers import HeadingController

    if kind == "heading":
        ctl = HeadingController(task.TaskConfig())
        return ctl, ctl.cfg, {"controller": "heading", "controller_metadata": ctl.metadata}
    if kind != "policy":
        raise EvaluationError(f"unknown controller {kind!r}; expected one of {CONTROLLERS}")
    if policy_path is None:
        policy_path = default_policy_path()
        if not Path(policy_path).exists():
            raise EvaluationError(
                f"no --policy given and the default policy {policy_path} does not exist; pass "
                "--policy FILE.npz (or --controller heading for the baseline)"
            )
    policy, cfg = load_policy(policy_path)
    desc = {
        "controller": "policy",
        "policy_path": str(Path(policy_path).resolve()),
        "policy_metadata": dict(policy.metadata),
    }
    return policy, cfg, desc


def check_model(model_path: str | os.PathLike, cfg: task.TaskConfig) -> None:
    """The scene must load and have the task's interface (base free joint, actuator names)."""
    from scorpion_mjx.replay import ReplayEnv

    if not Path(model_path).exists():
        raise EvaluationError(f"model file not found: {model_path}")
    try:
        ReplayEnv(model_path, cfg)
    except Exception as exc:  # noqa: BLE001 - XML errors, missing names, bad timestep
        msg = " ".join(str(exc).split())
        raise EvaluationError(f"cannot use model {model_path}: {msg}") from exc


# ------------------------------------------------------------------------------- outputs
def check_writable(out_dir: str | os.PathLike) -> Path:
    """Create ``out_dir`` if needed and prove a file can be written there."""
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=out, prefix=".write-test-", delete=True):
            pass
    except OSError as exc:
        raise EvaluationError(
            f"output directory {out} is not writable: {exc.strerror or exc}"
        ) from exc
    return out


def _json_default(o: Any) -> Any:
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def _clean(o: Any) -> Any:
    """NaN/inf -> None so the report is strict JSON."""
    if isinstance(o, dict):
        return {k: _clean(v) for k, v in o.items()}
    if isinstance(o, list | tuple):
        return [_clean(v) for v in o]
    if isinstance(o, float | np.floating) and not math.isfinite(float(o)):
        return None
    return o


def write_json_atomic(obj: Any, path: str | os.PathLike) -> None:
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            json.dump(_clean(obj), fh, indent=2, default=_json_default, allow_nan=False)
            fh.write("\n")
            fh.flush()
            os.fsync(fh.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _versions() -> dict[str, str]:
    from importlib import metadata

    out = {"python": platform.python_version()}
    for name in ("scorpion_mjx", "mujoco", "mujoco-mjx", "jax", "numpy"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


# ------------------------------------------------------------------------------ the run
def evaluate_controller(
    controller: Any,
    cfg: task.TaskConfig,
    *,
    model_path: str | os.PathLike | None = None,
    protocol: str = "random-starts",
    runs: int = 25,
    steps: int = 1000,
    seed: int = 0,
    margin_cm: float = metrics.MARGIN_CM,
    window_s: float = metrics.WINDOW_S,
    engine: str = "mujoco",
    shift_phase_s: float = 200.0,
    progress: bool = True,
    workers: int | None = None,
    scenario: Any = None,
    bullet_settings: Any = None,
) -> tuple[dict[str, Any], dict[str, protocols.Rollout]]:
    """Run the protocols; return ({protocol: result}, {protocol: rollout}). Writes nothing.

    ``scenario``: a ``scorpion_mjx.scenarios`` scenario the runs happen in (None: nominal);
    ``bullet_settings``: PyBullet's solver settings (``engine="pybullet"``)."""
    names = protocols.PROTOCOLS if protocol == "all" else (protocol,)
    for name in names:
        if name not in protocols.PROTOCOLS:
            raise EvaluationError(f"unknown protocol {name!r}; expected {protocols.PROTOCOLS}")
    if engine not in protocols.ENGINES:
        raise EvaluationError(f"unknown engine {engine!r}; expected {protocols.ENGINES}")
    results, rollouts = {}, {}
    for name in names:
        t0 = time.perf_counter()
        if name == "random-starts":
            res, roll = protocols.random_starts(
                engine,
                model_path,
                cfg,
                controller,
                runs=runs,
                steps=steps,
                seed=seed,
                margin_cm=margin_cm,
                window_s=window_s,
                progress=progress,
                workers=workers,
                scenario=scenario,
                bullet_settings=bullet_settings,
            )
        else:
            phases = (((-50.0, -50.0), shift_phase_s), ((0.0, 0.0), shift_phase_s))
            res, roll = protocols.waypoint_shift(
                engine,
                model_path,
                cfg,
                controller,
                seed=seed,
                margin_cm=margin_cm,
                window_s=window_s,
                phases=phases,
                progress=progress,
                workers=workers,
                scenario=scenario,
                bullet_settings=bullet_settings,
            )
        res["wall_time_s"] = time.perf_counter() - t0
        res["timing"] = dict(roll.timing)
        results[name], rollouts[name] = res, roll
    return results, rollouts


def run_evaluation(
    controller: Any = None,
    *,
    policy_path: str | os.PathLike | None = None,
    controller_kind: str = "policy",
    task_config: task.TaskConfig | None = None,
    model_path: str | os.PathLike | None = None,
    protocol: str = "random-starts",
    runs: int = 25,
    steps: int = 1000,
    seed: int = 0,
    margin_cm: float = metrics.MARGIN_CM,
    window_s: float = metrics.WINDOW_S,
    engine: str = "mujoco",
    shift_phase_s: float = 200.0,
    out_dir: str | os.PathLike | None = None,
    video: bool = False,
    plots: bool = True,
    compare_baseline: bool = False,
    progress: bool = True,
    workers: int | None = None,
    bullet_settings: Any = None,
    gait_check_s: float | None = None,
) -> dict[str, Any]:
    """Evaluate a controller on the paper's protocols and (with ``out_dir``) write the results.

    Pass a ready ``controller`` (callable obs -> action) with its ``task_config``, a policy
    file path as ``controller`` (or ``policy_path``), or let
    ``controller_kind`` ("policy" with ``policy_path``, or "heading") pick one. Returns the
    report dict that is also written to ``out_dir/report.json``.

    ``engine="pybullet"`` runs the protocols in PyBullet (``evaluation.bullet_replay``, solver
    ``bullet_settings``); ``gait_check_s`` adds a walk-and-turn check of that many seconds in
    the chosen engine and in C MuJoCo (speed, yaw rate, loop gaps) to the report.
    """
    t_start = time.perf_counter()
    if isinstance(controller, str | os.PathLike):  # run_evaluation("policy.npz", ...)
        controller, policy_path, controller_kind = None, controller, "policy"
    out = check_writable(out_dir) if out_dir is not None else None
    if controller is None:
        controller, cfg, desc = make_controller(controller_kind, policy_path)
    else:
        cfg = task_config if task_config is not None else task.TaskConfig()
        desc = {
            "controller": getattr(controller, "name", type(controller).__name__),
            "controller_metadata": dict(getattr(controller, "metadata", {}) or {}),
        }
    check_controller(controller, cfg, desc["controller"])
    if model_path is None:
        from scorpion_mjx.paths import scene_path

        model_path = scene_path()
    check_model(model_path, cfg)
    if protocol != "all" and protocol not in protocols.PROTOCOLS:
        raise EvaluationError(f"unknown protocol {protocol!r}; expected {protocols.PROTOCOLS}")
    if engine not in protocols.ENGINES:
        raise EvaluationError(f"unknown engine {engine!r}; expected {protocols.ENGINES}")
    if out is not None:
        # Everything checked: from here on, a report from an earlier evaluation in this
        # directory must not pass for this one's result.
        (out / REPORT_NAME).unlink(missing_ok=True)

    kw = dict(
        model_path=model_path,
        protocol=protocol,
        runs=runs,
        steps=steps,
        seed=seed,
        margin_cm=margin_cm,
        window_s=window_s,
        engine=engine,
        shift_phase_s=shift_phase_s,
        progress=progress,
        workers=workers,
        bullet_settings=bullet_settings,
    )
    results, rollouts = evaluate_controller(controller, cfg, **kw)
    report = _assemble(results, desc, cfg, kw)

    if compare_baseline and desc["controller"] != "heading":
        from scorpion_mjx.evaluation.controllers import HeadingController

        base = HeadingController(cfg)
        b_results, b_rollouts = evaluate_controller(base, cfg, **kw)
        report["baseline"] = _assemble(
            b_results, {"controller": "heading", "controller_metadata": base.metadata}, cfg, kw
        )
    else:
        b_rollouts = None
    if gait_check_s:
        report["gait_check"] = gait_checks(engine, model_path, cfg, gait_check_s, bullet_settings)

    if out is not None:
        files = []
        if plots:
            files += _plots(rollouts, out, margin_cm, cfg, desc["controller"], "")
            if b_rollouts is not None:
                files += _plots(b_rollouts, out, margin_cm, cfg, "heading", "baseline_")
        report["plots"] = files
        if video:
            report["video"] = _video(
                rollouts, results, controller, cfg, model_path, out, engine, bullet_settings
            )
    report["wall_time_s"] = time.perf_counter() - t_start
    if out is not None:
        write_json_atomic(report, out / REPORT_NAME)
        report["report_path"] = str(out / REPORT_NAME)
    return report


def _assemble(results: dict, desc: dict, cfg: task.TaskConfig, kw: dict) -> dict[str, Any]:
    from scorpion_mjx.replay import ReplayEnv

    primary = results.get("random-starts") or next(iter(results.values()))
    env = ReplayEnv(kw["model_path"], cfg)
    keys = (
        "runs",
        "converged",
        "failure_rate",
        "mean_final_error_cm",
        "median_final_error_cm",
        "max_final_error_cm",
        "mean_time_to_margin_s",
        "median_time_to_margin_s",
        "max_time_to_margin_s",
        "invalid_physics_runs",
    )
    engine_facts: dict[str, Any] = {}
    if kw["engine"] == "pybullet":
        import dataclasses

        from scorpion_mjx.evaluation.bullet_replay import BulletSettings

        settings = kw.get("bullet_settings") or BulletSettings()
        engine_facts = {
            "bullet_settings": dataclasses.asdict(settings),
            "loop_gap_max_mm": primary.get("loop_gap_max_mm"),
            "loop_gap_mean_mm": primary.get("loop_gap_mean_mm"),
        }
    return {
        **{k: primary.get(k) for k in keys},
        **engine_facts,
        "protocol": primary["protocol"],
        "seed": kw["seed"],
        "margin_cm": kw["margin_cm"],
        "window_s": kw["window_s"],
        "engine": kw["engine"],
        **desc,
        "task_config": cfg.to_dict(),
        "model_path": str(Path(kw["model_path"]).resolve()),
        "timestep_s": float(env.model.opt.timestep),
        "substeps": env.substeps,
        "per_run": primary["per_run"],
        "protocols": results,
        "versions": _versions(),
        "machine": {"platform": platform.platform(), "cpu_count": os.cpu_count()},
        "created": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }


def gait_checks(
    engine: str,
    model_path: Any,
    cfg: task.TaskConfig,
    seconds: float,
    bullet_settings: Any = None,
    scenario: Any = None,
) -> dict[str, Any]:
    """``bullet_replay.gait_check`` (walk, turn in place) in C MuJoCo and, where it is the
    engine, in PyBullet: {engine: result}."""
    from scorpion_mjx.evaluation.bullet_replay import gait_check

    out = {}
    for name in dict.fromkeys(("mujoco", engine)):
        if name not in mujoco_engine.STEPPED_ENGINES:
            continue
        env = mujoco_engine.make_replay_env(name, model_path, cfg, scenario, bullet_settings)
        try:
            out[name] = gait_check(env, seconds)
        finally:
            getattr(env, "close", lambda: None)()
    return out


def _plots(rollouts, out, margin_cm, cfg, title, prefix) -> list[str]:
    from scorpion_mjx.evaluation import plots

    files = []
    if "random-starts" in rollouts:
        files += plots.random_starts_plots(
            rollouts["random-starts"], out, margin_cm, cfg.arena_half_cm, title, prefix
        )
    if "waypoint-shift" in rollouts:
        files += plots.waypoint_shift_plots(rollouts["waypoint-shift"], out, title, prefix)
    return files


def _video(
    rollouts, results, controller, cfg, model_path, out, engine="mujoco", bullet_settings=None
) -> str:
    from scorpion_mjx.evaluation import video

    if "random-starts" in rollouts:
        row = results["random-starts"]["per_run"][0]
        roll, name = rollouts["random-starts"], "random_starts_run0"
    else:
        row = results["waypoint-shift"]["per_run"][0]
        roll, name = rollouts["waypoint-shift"], "waypoint_shift"
    targets = roll.target_cm[1:]
    try:
        path = video.record_run(
            model_path,
            cfg,
            controller,
            (row["start_x_cm"], row["start_y_cm"]),
            row["start_yaw_rad"],
            targets,
            out / name,
            engine=engine if engine in mujoco_engine.STEPPED_ENGINES else "mujoco",
            bullet_settings=bullet_settings,
        )
    except RuntimeError as exc:
        raise EvaluationError(str(exc)) from exc
    return path.name


# ------------------------------------------------------------------------------- printing
def format_table(report: dict[str, Any]) -> str:
    """Per-run rows and the summary of each protocol, as text."""
    lines = []
    for label, rep in [("", report)] + (
        [("baseline ", report["baseline"])] if "baseline" in report else []
    ):
        ctl = rep.get("controller")
        for name, res in rep["protocols"].items():
            lines.append(
                f"== {label}{ctl} | {name} | engine {rep['engine']} | margin "
                f"{rep['margin_cm']:g} cm =="
            )
            if name == "random-starts":
                lines.append(
                    f"{'run':>3} {'start x':>8} {'start y':>8} {'yaw':>6} "
                    f"{'final cm':>9} {'t_reach s':>9} {'conv':>5}"
                )
                for r in res["per_run"]:
                    lines.append(
                        f"{r['run']:>3} {r['start_x_cm']:>8.1f} {r['start_y_cm']:>8.1f} "
                        f"{r['start_yaw_rad']:>6.2f} {_f(r['final_error_cm']):>9} "
                        f"{_f(r['time_to_margin_s']):>9} {'yes' if r['converged'] else 'NO':>5}"
                        + ("  (invalid physics)" if r["invalid_physics"] else "")
                    )
            else:
                for p in res["phases"]:
                    lines.append(
                        f"target {tuple(p['target_cm'])} from {p['start_s']:g} s: final "
                        f"{_f(p['final_error_cm'])} cm, reached margin after "
                        f"{_f(p['time_to_margin_s'])} s, converged "
                        f"{'yes' if p['converged'] else 'NO'}"
                    )
            lines.append(
                f"converged {res['converged']}/{res['runs']} (failure rate "
                f"{res['failure_rate']:.0%}); final error mean {_f(res['mean_final_error_cm'])}"
                + (
                    f" / median {_f(res.get('median_final_error_cm'))} / max "
                    f"{_f(res.get('max_final_error_cm'))} cm; time to margin mean "
                    f"{_f(res.get('mean_time_to_margin_s'))} s"
                    if name == "random-starts"
                    else " cm"
                )
                + f"; wall {res['wall_time_s']:.1f} s"
            )
        if rep.get("loop_gap_max_mm") is not None:
            lines.append(
                f"PyBullet loop gaps ({label or ''}{ctl}): max {rep['loop_gap_max_mm']:.2f} mm, "
                f"mean of each step's largest {rep['loop_gap_mean_mm']:.2f} mm"
            )
    for engine, res in report.get("gait_check", {}).items():
        for gait in GAIT_NAMES:
            g = res[gait]
            lines.append(
                f"gait check {engine} {gait}: {g['speed_cm_s']:.2f} cm/s, yaw rate "
                f"{g['yaw_rate_rad_s']:.3f} rad/s, loop gap max {g['loop_gap_max_mm']:.2f} mm"
            )
    if "baseline" in report:
        a, b = report, report["baseline"]
        lines.append("== comparison (random-starts or first protocol) ==")
        lines.append(f"{'':12} {'converged':>10} {'mean final cm':>14} {'median cm':>10}")
        for lab, r in ((a.get("controller"), a), ("heading", b)):
            lines.append(
                f"{lab:12} {str(r['converged']) + '/' + str(r['runs']):>10} "
                f"{_f(r['mean_final_error_cm']):>14} "
                f"{_f(r.get('median_final_error_cm')):>10}"
            )
    return "\n".join(lines)


def _f(x: Any) -> str:
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.2f}"
