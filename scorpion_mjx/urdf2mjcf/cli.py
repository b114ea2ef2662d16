"""Command line: ``scorpion-urdf2mjcf URDF [--config CFG.toml] --out DIR [--check]``.

Without ``--check`` it writes ``DIR/<model>.xml``, ``DIR/scene.xml`` and ``DIR/meshes/*``.
With ``--check`` it writes nothing and exits 1 (listing the differences) if the files in DIR
are not what a fresh conversion gives. Errors print one line to stderr and exit 2; warnings
print one line each to stderr; what MJX-JAX / MuJoCo Warp would not simulate is printed after
the summary. ``--strict``, ``--mesh-dir``, ``--package`` and ``--xacro-arg`` add to the config.
"""

from __future__ import annotations

import argparse
import dataclasses
import difflib
import json
import sys
from pathlib import Path

from scorpion_mjx.urdf2mjcf.config import ConversionConfig, load_config
from scorpion_mjx.urdf2mjcf.converter import ConversionResult, convert, write_mjcf
from scorpion_mjx.urdf2mjcf.errors import URDFConversionError
from scorpion_mjx.urdf2mjcf.mjx_check import ok_line
from scorpion_mjx.urdf2mjcf.xacro_input import parse_xacro_args


def check_files(res: ConversionResult, out_dir: Path) -> list[str]:
    """Return one line per difference between ``out_dir`` and a fresh conversion."""
    problems = []
    for rel, data in res.files().items():
        p = out_dir / rel
        if not p.is_file():
            problems.append(f"{p}: missing")
            continue
        have = p.read_bytes()
        if have == data:
            continue
        try:
            a, b = have.decode().splitlines(), data.decode().splitlines()
        except UnicodeDecodeError:
            problems.append(f"{p}: binary content differs")
            continue
        diff = [
            ln
            for ln in difflib.unified_diff(a, b, lineterm="", n=0)
            if ln.startswith(("+", "-")) and not ln.startswith(("+++", "---"))
        ]
        first = diff[0][:160] if diff else ""
        problems.append(f"{p}: {len(diff)} changed lines (first: {first})")
    return problems


def _with_cli_options(cfg: ConversionConfig, args: argparse.Namespace) -> ConversionConfig:
    packages = {}
    for item in args.package:
        name, sep, folder = item.partition("=")
        if not sep or not name or not folder:
            raise URDFConversionError(f"--package {item!r} is not of the form NAME=DIR")
        packages[name] = folder
    return dataclasses.replace(
        cfg,
        strict=cfg.strict or args.strict,
        mesh_search_path=tuple(cfg.mesh_search_path) + tuple(args.mesh_dir),
        package_dirs={**cfg.package_dirs, **packages},
        xacro_args={**cfg.xacro_args, **parse_xacro_args(args.xacro_arg)},
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="scorpion-urdf2mjcf",
        description="Convert a URDF (with <loop_joint> closures and transmissions) to MJCF.",
    )
    ap.add_argument("urdf", help="input URDF file")
    ap.add_argument("--config", help="TOML conversion config (default: built-in defaults)")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument(
        "--check", action="store_true", help="exit 1 if DIR differs from a fresh conversion"
    )
    ap.add_argument("--report", action="store_true", help="print the conversion report as JSON")
    ap.add_argument(
        "--strict",
        action="store_true",
        help="refuse what MuJoCo's URDF import accepts with an interpretation (see warnings)",
    )
    ap.add_argument(
        "--mesh-dir",
        action="append",
        default=[],
        metavar="DIR",
        help="also look for mesh files in DIR (repeatable)",
    )
    ap.add_argument(
        "--package",
        action="append",
        default=[],
        metavar="NAME=DIR",
        help="folder of package NAME for package:// paths and $(find NAME) (repeatable)",
    )
    ap.add_argument(
        "--xacro-arg",
        action="append",
        default=[],
        metavar="NAME:=VALUE",
        help="argument of a .xacro input (repeatable)",
    )
    args = ap.parse_args(argv)
    out = Path(args.out)
    try:
        cfg = load_config(args.config) if args.config else ConversionConfig()
        cfg = _with_cli_options(cfg, args)
        res = convert(args.urdf, cfg)
    except URDFConversionError as e:
        print(f"scorpion-urdf2mjcf: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"scorpion-urdf2mjcf: error: {e}", file=sys.stderr)
        return 2
    except Exception as e:  # a converter bug: still one line, but say what it was
        msg = " ".join(str(e).split())
        print(f"scorpion-urdf2mjcf: internal error: {type(e).__name__}: {msg}", file=sys.stderr)
        return 2
    for w in res.report.get("warnings", []):
        print(f"scorpion-urdf2mjcf: warning: {w}", file=sys.stderr)
    if args.check:
        problems = check_files(res, out)
        if problems:
            print(f"{out}: out of date with {args.urdf} ({len(problems)} files differ):")
            for line in problems:
                print(f"  {line}")
            return 1
        print(f"{out}: up to date")
        return 0
    try:
        paths = write_mjcf(res, out)
    except OSError as e:
        print(f"scorpion-urdf2mjcf: error: cannot write {out}: {e}", file=sys.stderr)
        return 2
    r = res.report
    print(
        f"wrote {len(paths)} files to {out}: {r['nbody'] - 1} bodies, {r['njnt']} joints, "
        f"{r['nloops']} loops, {r['nactuators']} actuators"
    )
    for line in r["mjx"] or [ok_line(r["collision_pairs"])]:
        print(line)
    if args.report:
        print(json.dumps(r, indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
