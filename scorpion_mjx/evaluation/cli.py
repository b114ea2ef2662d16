"""Command line of ``evaluate.py``: the paper's waypoint-tracking evaluation of a policy.

Examples::

    python evaluate.py --policy models/policies/scorpion_ppo.npz --out runs/eval
    python evaluate.py --controller heading --protocol all --out runs/heading
    python evaluate.py --policy p.npz --engine mjx --compare-baseline --video
    python evaluate.py --engine pybullet --compare-baseline --gait-check-s 10
    python evaluate.py --scenario friction,payload,slope_up --engines mujoco,pybullet
    python evaluate.py --scenarios all --policy robust.npz --out runs/scenarios

Exit codes: 0 done, 1 an error the message explains (policy, model, output directory),
2 a bad command line.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

PROG = "evaluate.py"
ENGINE_NAMES: tuple[str, ...] = ("mujoco", "mjx", "pybullet")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog=PROG,
        description="Evaluate a scorpion_mjx policy (or the heading-controller baseline) on "
        "the paper's waypoint-tracking protocols; writes report.json, plots and an optional "
        "video to --out.",
    )
    p.add_argument(
        "--policy",
        action="append",
        default=None,
        help="policy .npz (default: models/policies/scorpion_ppo.npz if present); with "
        "--scenario, may be given several times: one table column each",
    )
    p.add_argument(
        "--controller",
        choices=("policy", "heading"),
        default="policy",
        help="the policy, or the hand-written heading controller (default: policy)",
    )
    p.add_argument(
        "--protocol",
        choices=("random-starts", "waypoint-shift", "all"),
        default="random-starts",
        help="default: random-starts (the paper's 25 runs)",
    )
    p.add_argument("--runs", type=int, default=25, help="random-starts runs (default 25)")
    p.add_argument(
        "--steps",
        type=int,
        default=1000,
        help="control steps per random-starts run (default 1000 = 100 s)",
    )
    p.add_argument(
        "--shift-phase-s",
        type=float,
        default=200.0,
        help="waypoint-shift: seconds per target (default 200)",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the start draws (default 0)")
    p.add_argument(
        "--margin-cm", type=float, default=5.0, help="convergence margin in cm (default 5)"
    )
    p.add_argument(
        "--window-s",
        type=float,
        default=10.0,
        help="a run converges if it stays within the margin this long at its end (default 10 s)",
    )
    p.add_argument(
        "--engine",
        choices=ENGINE_NAMES,
        default="mujoco",
        help="C MuJoCo replay (default), all runs batched in MJX, or PyBullet (the paper's "
        "engine: the URDF with its loops closed by point-to-point constraints)",
    )
    p.add_argument(
        "--bullet-settings",
        choices=("paper", "tight"),
        default="paper",
        help="PyBullet solver: paper = 1/150 s, 100 iterations (default); tight = 4 sub-steps "
        "per 1/150 s step (loops < 1 mm walking and turning, ~4x the time)",
    )
    p.add_argument(
        "--gait-check-s",
        type=float,
        default=None,
        help="also walk and turn in place this many seconds in C MuJoCo and the engine: "
        "speed, yaw rate, loop gaps (e.g. 10)",
    )
    p.add_argument(
        "--scenario",
        default=None,
        metavar="NAME[,NAME...]",
        help="scenario table: run the protocol once per scenario (a preset name, "
        "'kind:param=value', several joined by '+'; 'all' = every preset) for the heading "
        "baseline and each policy; writes scenario_table.json/.md/.png",
    )
    p.add_argument(
        "--scenarios",
        dest="scenario_all",
        choices=("all",),
        default=None,
        help="--scenarios all: every preset scenario (same as --scenario all)",
    )
    p.add_argument(
        "--engines",
        default=None,
        metavar="ENGINE[,ENGINE...]",
        help="scenario table: engines to run each scenario in (default: --engine), e.g. "
        "mujoco,pybullet; the table then gives the difference between them",
    )
    p.add_argument(
        "--resume",
        action="store_true",
        help="scenario table: reuse the cells an interrupted run with the same settings left "
        "in --out (scenario_table.partial.json)",
    )
    p.add_argument(
        "--no-heading",
        action="store_true",
        help="scenario table: leave out the heading-controller column",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        help="processes for --engine mujoco (default: one per CPU core; 1 for small jobs)",
    )
    p.add_argument("--model", default=None, help="scene MJCF (default: models/mjcf/scene.xml)")
    p.add_argument("--out", default="runs/eval", help="output directory (default: runs/eval)")
    p.add_argument("--video", action="store_true", help="render one run to MP4 (GIF fallback)")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument(
        "--compare-baseline",
        action="store_true",
        help="also evaluate the heading controller and print both",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar or table")
    return p


def _check_args(p: argparse.ArgumentParser, a: argparse.Namespace) -> None:
    if a.runs < 1:
        p.error("--runs must be >= 1")
    if a.steps < 1:
        p.error("--steps must be >= 1")
    if not a.margin_cm > 0:
        p.error("--margin-cm must be > 0")
    if not a.window_s > 0:
        p.error("--window-s must be > 0")
    if not a.shift_phase_s > 0:
        p.error("--shift-phase-s must be > 0")
    if a.workers is not None and a.workers < 1:
        p.error("--workers must be >= 1")
    if a.policy is not None and a.controller == "heading":
        p.error("--policy and --controller heading exclude each other")
    if a.gait_check_s is not None and not a.gait_check_s > 0:
        p.error("--gait-check-s must be > 0")
    if a.scenario_all:
        if a.scenario is not None:
            p.error("--scenario and --scenarios all exclude each other")
        a.scenario = "all"
    if a.scenario is None:
        if a.policy is not None and len(a.policy) > 1:
            p.error("several --policy files need --scenario (one table column each)")
        for opt, val in (
            ("--engines", a.engines),
            ("--no-heading", a.no_heading or None),
            ("--resume", a.resume or None),
        ):
            if val is not None:
                p.error(f"{opt} needs --scenario")
        return
    if a.protocol != "random-starts":
        p.error("--scenario runs the random-starts protocol; leave --protocol out")
    if a.compare_baseline:
        p.error("--scenario has the heading baseline as a column already; drop --compare-baseline")
    if a.no_heading and a.controller == "heading":
        p.error("--no-heading and --controller heading leave no column")
    engines = [e.strip() for e in (a.engines or a.engine).split(",") if e.strip()]
    bad = [e for e in engines if e not in ENGINE_NAMES]
    if bad or not engines:
        p.error(
            f"--engines: unknown engine(s) {bad or a.engines!r}; expected mujoco, mjx, pybullet"
        )
    if len(set(engines)) != len(engines):
        p.error(f"--engines names an engine twice: {a.engines}")
    a.engine_list = engines


def scenario_items(text: str) -> list[tuple[str, object]]:
    """(row name, scenario) for each comma-separated spelling; "all" = every preset."""
    from scorpion_mjx import scenarios

    if text.strip() == "all":
        return list(scenarios.PRESETS.items())
    names = [t.strip() for t in text.split(",") if t.strip()]
    if not names:
        raise scenarios.ScenarioError(f"no scenario in {text!r}")
    if len(set(names)) != len(names):
        raise scenarios.ScenarioError(f"a scenario is listed twice in {text!r}")
    return [(n, scenarios.parse(n)) for n in names]


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    _check_args(parser, args)
    # Heavy imports only after the command line is known: the GL backend must be chosen
    # before mujoco is imported, and JAX's CPU thread setting before jax.
    from scorpion_mjx.evaluation.runner import EvaluationError, check_writable

    def fail(msg: str) -> int:
        print(f"{PROG}: error: {msg}", file=sys.stderr)
        return 1

    if "pybullet" in ([args.engine] + getattr(args, "engine_list", [])):
        import importlib.util

        if importlib.util.find_spec("pybullet") is None:
            return fail("--engine pybullet needs PyBullet: pip install 'scorpion_mjx[bullet]'")

    if args.scenario is not None:
        if args.video:  # before anything imports mujoco (the scenarios do)
            from scorpion_mjx.evaluation.video import choose_gl_backend

            backend, why = choose_gl_backend()
            if backend is None:
                return fail(f"--video: {why}")
        from scorpion_mjx import scenarios

        try:
            args.scenario_items = scenario_items(args.scenario)
        except scenarios.ScenarioError as exc:
            parser.error(f"--scenario: {exc}")
        return _scenario_main(args, fail)
    try:
        check_writable(args.out)
        if args.video:
            from scorpion_mjx.evaluation.video import choose_gl_backend

            backend, why = choose_gl_backend()
            if backend is None:
                return fail(f"--video: {why}")
        if args.engine == "mjx" and "jax" not in sys.modules:
            os.environ.setdefault("NPROC", "1")
        from scorpion_mjx.evaluation.runner import format_table, run_evaluation

        report = run_evaluation(
            policy_path=args.policy[0] if args.policy else None,
            controller_kind=args.controller,
            model_path=args.model,
            protocol=args.protocol,
            runs=args.runs,
            steps=args.steps,
            seed=args.seed,
            margin_cm=args.margin_cm,
            window_s=args.window_s,
            engine=args.engine,
            shift_phase_s=args.shift_phase_s,
            out_dir=args.out,
            video=args.video,
            plots=not args.no_plots,
            compare_baseline=args.compare_baseline,
            progress=not args.quiet,
            workers=args.workers,
            bullet_settings=_bullet_settings(args),
            gait_check_s=args.gait_check_s,
        )
    except EvaluationError as exc:
        return fail(str(exc))
    except KeyboardInterrupt:
        return fail("interrupted; no report written")
    if not args.quiet:
        print(format_table(report))
    print(f"report: {report['report_path']} (wall {report['wall_time_s']:.1f} s)")
    return 0


def _bullet_settings(args: argparse.Namespace) -> object:
    from scorpion_mjx.evaluation.bullet_replay import SETTINGS

    return SETTINGS[args.bullet_settings]


def _scenario_main(args: argparse.Namespace, fail) -> int:
    """``--scenario``: the scenario table (``evaluation.scenario_table``)."""
    from scorpion_mjx.evaluation.runner import EvaluationError, check_writable

    try:
        out = check_writable(args.out)
        if "mjx" in args.engine_list and "jax" not in sys.modules:
            os.environ.setdefault("NPROC", "1")
        from scorpion_mjx.evaluation import scenario_table as st

        columns = st.make_columns(
            heading=not args.no_heading,
            policies=None if args.controller == "heading" else (args.policy or [None]),
        )
        table = st.run_table(
            args.scenario_items,
            columns,
            engines=args.engine_list,
            model_path=args.model,
            runs=args.runs,
            steps=args.steps,
            seed=args.seed,
            margin_cm=args.margin_cm,
            window_s=args.window_s,
            workers=args.workers,
            bullet_settings=_bullet_settings(args),
            progress=not args.quiet,
            partial_path=out / st.PARTIAL_NAME,
            resume=args.resume,
        )
        files = st.write_table(table, out, plot=not args.no_plots)
        if args.video:
            files += st.scenario_videos(table, columns, out)
    except EvaluationError as exc:
        return fail(str(exc))
    except KeyboardInterrupt:
        return fail("interrupted; no table written")
    if not args.quiet:
        print(st.format_markdown(table))
    print("wrote: " + ", ".join(str(f) for f in files))
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
