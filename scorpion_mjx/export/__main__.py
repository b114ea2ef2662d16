"""``python -m scorpion_mjx.export POLICY.npz --format onnx|c [--out FILE] [--check N]``.

Turns a NumPy policy file (the shipped ``models/policies/scorpion_ppo.npz`` or one written by
``train.py``) into an ONNX model or a C99 header; ``train.py --export RUN --format ...`` does
the same from a training run's checkpoint. Needs NumPy (and ``onnx`` for ONNX), not JAX.
"""

from __future__ import annotations

import argparse
import os
import sys

from scorpion_mjx.export.check import TOLERANCE, max_error
from scorpion_mjx.export.formats import SUFFIXES, ExportError, default_out, export_policy
from scorpion_mjx.policy import Policy, PolicyFileError

#: What this command writes (``npz`` would only copy its input).
CLI_FORMATS = ("onnx", "c")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m scorpion_mjx.export",
        description="Export a policy .npz as an ONNX model or a C99 header, normaliser, "
        "action squashing and task metadata included (docs/export.md).",
    )
    parser.add_argument("policy", metavar="POLICY.npz", help="policy file to export")
    parser.add_argument(
        "--format",
        choices=CLI_FORMATS,
        default=None,
        help="onnx (ONNX model, needs the onnx package) or c (C99 header); default: from "
        "the --out suffix (.onnx or .h)",
    )
    parser.add_argument(
        "--out",
        default=None,
        help="file to write (default: POLICY with the format's suffix, .onnx or .h)",
    )
    parser.add_argument(
        "--check",
        type=int,
        metavar="N",
        default=0,
        help="then run the written file (onnxruntime, or the C compiler) on N sampled "
        "observations and compare it with the NumPy Policy; exit 1 above "
        f"{TOLERANCE:g}",
    )
    return parser


def resolve_format(fmt: str | None, out: str | None, allowed: tuple[str, ...]) -> str:
    """``fmt`` or the one ``out``'s suffix implies; ``ExportError`` when neither decides."""
    if fmt is not None:
        return fmt
    suffix = os.path.splitext(out or "")[1].lower()
    by_suffix = {SUFFIXES[f]: f for f in allowed}
    if suffix in by_suffix:
        return by_suffix[suffix]
    raise ExportError(
        f"say which format with --format ({', '.join(allowed)})"
        + (f"; the suffix of --out {out} does not tell" if out else "")
    )


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.check < 0:
        parser.error(f"--check N needs N >= 0, got {args.check}")
    try:
        fmt = resolve_format(args.format, args.out, CLI_FORMATS)
        out = args.out or default_out(args.policy, fmt)
        policy = Policy.load(args.policy)
        export_policy(policy, out, fmt)
        print(
            f"wrote {out} ({fmt}): obs {policy.observation_size} -> action "
            f"{policy.action_size}, hidden {list(policy.hidden_sizes)}"
        )
        if not args.check:
            return 0
        err = max_error(policy, out, fmt, args.check)
    except (PolicyFileError, ExportError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    ok = err <= TOLERANCE
    print(
        f"check: {out} against the NumPy Policy on {args.check} observations: max |error| "
        f"{err:.2e} ({'within' if ok else 'ABOVE'} {TOLERANCE:g})"
    )
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
