"""The converter on published robot descriptions: every URDF of each installed source package,
loaded by MuJoCo's own importer and by the converter (default settings), compared in four
variants (fixed / floating base x static bodies fused / not) by :mod:`agreement`.

A file passes if MuJoCo's import loads it and the converter converts it and agrees in every
variant MuJoCo's import accepts, or if MuJoCo's import refuses it and the converter either
refuses it too (with an error naming the element) or converts it (what MuJoCo cannot read:
DAE or ASCII STL meshes, ...).

Usage::

    python -m scorpion_mjx.urdf2mjcf.corpus                 # every file of every source
    python -m scorpion_mjx.urdf2mjcf.corpus --ci            # the CI subset
    python -m scorpion_mjx.urdf2mjcf.corpus --markdown      # print the table of the docs
    python -m scorpion_mjx.urdf2mjcf.corpus --write-doc docs/converter.md   # ... into the page
    python -m scorpion_mjx.urdf2mjcf.corpus --source pybullet_data --jobs 2

Sources: ``pybullet_data`` (``pip install pybullet``), ``example-robot-data`` and
``gym-ignition-models`` (``pip install 'scorpion_mjx[corpus]'``); a source not installed is
listed as skipped, with the reason.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.metadata
import importlib.util
import json
import multiprocessing
import re
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import mujoco

from scorpion_mjx.urdf2mjcf.agreement import FileAgreement, check_file
from scorpion_mjx.urdf2mjcf.config import ConversionConfig


@dataclass(frozen=True)
class Source:
    """A published package of robot descriptions."""

    name: str
    install: str  # how to get it
    locate: Callable[[], Path | None]  # its folder of URDFs, None if not installed
    search_path: bool = False  # the package folder is a mesh search path (PyBullet's habit)

    def root(self) -> Path | None:
        try:
            return self.locate()
        except Exception:  # not installed, or installed without its data
            return None

    def files(self) -> list[str]:
        root = self.root()
        if root is None:
            return []
        return sorted(str(p.relative_to(root)) for p in root.rglob("*.urdf"))

    def config(self) -> ConversionConfig:
        root = self.root()
        dirs = (str(root),) if self.search_path and root is not None else ()
        return ConversionConfig(mesh_search_path=dirs)


def _pybullet_data() -> Path | None:
    if importlib.util.find_spec("pybullet_data") is None:
        return None
    import pybullet_data

    return Path(pybullet_data.getDataPath())


def _dist_folder(dist: str, rel: str) -> Path | None:
    try:
        d = importlib.metadata.distribution(dist)
    except importlib.metadata.PackageNotFoundError:
        return None
    p = Path(str(d.locate_file(rel)))
    return p if p.is_dir() else None


SOURCES = {
    s.name: s
    for s in (
        Source("pybullet_data", "pip install pybullet", _pybullet_data, search_path=True),
        Source(
            "example-robot-data",
            "pip install 'scorpion_mjx[corpus]'",
            lambda: _dist_folder(
                "example-robot-data", "cmeel.prefix/share/example-robot-data/robots"
            ),
        ),
        Source(
            "gym-ignition-models",
            "pip install 'scorpion_mjx[corpus]'",
            lambda: _dist_folder("gym-ignition-models", "gym_ignition_models"),
        ),
    )
}

#: A representative subset for CI (2 cores): arms, legged robots, a humanoid, grippers, a car,
#: objects; the interpretations the converter applies (massless bases, transmissions it skips,
#: mimics, content after </robot>, lower > upper, capsules, an OBJ MuJoCo refuses, commas in
#: numbers) and files MuJoCo refuses (bad inertias, a repeated <axis>, a bad number): about
#: 20 s on the 2-core VM with all three packages installed.
CI_SUBSET = {
    "pybullet_data": (
        "r2d2.urdf",
        "cartpole.urdf",
        "pendulum5.urdf",
        "humanoid/humanoid.urdf",
        "kuka_iiwa/model.urdf",
        "racecar/racecar.urdf",
        "quadruped/minitaur.urdf",
        "quadruped/spirit40.urdf",
        "franka_panda/panda.urdf",
        "biped/biped2d_pybullet.urdf",
        "spherical_joint_limit.urdf",
        "xarm/xarm6_robot.urdf",
        "random_urdfs/000/000.urdf",
        "tray/traybox.urdf",
        "laikago/laikago.urdf",
        "table_square/table_square.urdf",
        "bicycle/bike.urdf",
        "quadruped/spirit40newer.urdf",
    ),
    "gym-ignition-models": ("pendulum/pendulum.urdf", "panda/panda.urdf"),
    "example-robot-data": (
        "double_pendulum_description/urdf/double_pendulum.urdf",
        "so_arm_description/urdf/so100.urdf",
        "solo_description/robots/solo12.urdf",
    ),
}


@dataclass
class Row:
    source: str
    rel: str
    result: FileAgreement
    seconds: float


def _check(job: tuple[str, str]) -> Row:
    source, rel = job
    src = SOURCES[source]
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="urdf2mjcf_corpus_") as tmp:
        res = check_file(src.root() / rel, tmp, src.config())
    res.urdf = Path(rel)
    return Row(source, rel, res, time.perf_counter() - t0)


def jobs_for(sources: list[str], ci: bool) -> list[tuple[str, str]]:
    out = []
    for name in sources:
        files = SOURCES[name].files()
        if ci:
            files = [f for f in CI_SUBSET.get(name, ()) if f in set(files)]
        out += [(name, f) for f in files]
    return out


def run(jobs: list[tuple[str, str]], processes: int = 1, progress: bool = False) -> list[Row]:
    """Check every (source, relative path); ``processes`` > 1 runs them in a process pool."""
    rows = []
    if processes > 1:
        with multiprocessing.get_context("spawn").Pool(processes) as pool:
            for i, row in enumerate(pool.imap(_check, jobs, chunksize=4)):
                rows.append(row)
                if progress:
                    print(f"[{i + 1}/{len(jobs)}] {row.source}/{row.rel}", file=sys.stderr)
    else:
        for i, job in enumerate(jobs):
            rows.append(_check(job))
            if progress:
                print(f"[{i + 1}/{len(jobs)}] {job[0]}/{job[1]}", file=sys.stderr)
    return rows


# --------------------------------------------------------------------------------------------
# reporting


def _short(msg: str | None, n: int = 70) -> str:
    if msg is None:
        return ""
    msg = re.sub(r"^(XML )?Error: ", "", msg)
    msg = re.sub(r"(?<=['\s(])/[^'\s]*/", "", msg)  # absolute folders (of this machine)
    msg = msg.replace("|", "/")
    return msg if len(msg) <= n else msg[: n - 1] + "…"


def _err(x: float) -> str:
    return "0" if x == 0 else f"{x:.0e}"


def _mujoco_cell(r: FileAgreement) -> str:
    if r.empty:
        return "loads an empty model (no `<link>`)"
    return "loads" if r.mujoco_loads else f"refuses: {_short(r.mujoco_error)}"


def _ours_cell(r: FileAgreement) -> str:
    if not r.converts:
        return f"refuses: {_short(r.convert_error)}"
    n = len(r.warnings)
    return "converts" + (f" ({n} warning{'s' if n > 1 else ''})" if n else "")


def _variants_cell(r: FileAgreement) -> str:
    if not r.variants:
        return "-"
    ok = sum(v.ok for v in r.variants)
    return f"{ok}/{len(r.variants)}"


def _group_key(row: Row) -> str:
    """pybullet_data's 1000 random_urdfs/NNN/NNN.urdf objects are one table row."""
    if row.source == "pybullet_data" and row.rel.startswith("random_urdfs/"):
        return "random_urdfs/*"
    return row.rel


def summary(rows: list[Row]) -> dict:
    """Counts over rows: files, MuJoCo loads, converts + agrees, passes, worst errors."""
    empty = [r for r in rows if r.result.empty]
    loads = [r for r in rows if r.result.mujoco_loads and not r.result.empty]
    agree = [r for r in loads if r.result.converts and r.result.agrees]
    return {
        "files": len(rows),
        "empty": len(empty),
        "mujoco_loads": len(loads),
        "converts_and_agrees": len(agree),
        "mujoco_refuses": len(rows) - len(loads) - len(empty),
        "refused_by_both": sum(
            1 for r in rows if not r.result.mujoco_loads and not r.result.converts
        ),
        "converted_beyond_mujoco": sum(
            1 for r in rows if not r.result.mujoco_loads and r.result.converts
        ),
        "passed": sum(r.result.passed for r in rows),
        "worst_pose_err": max((r.result.pose_err for r in rows), default=0.0),
        "worst_inertia_err": max((r.result.inertia_err for r in rows), default=0.0),
        "variants_compared": sum(len(r.result.variants) for r in rows),
        "seconds": sum(r.seconds for r in rows),
    }


def markdown(rows: list[Row], skipped: dict[str, str]) -> str:
    """The corpus table: one row per robot (random objects grouped), then the totals."""
    lines = [
        "| source | robot | bodies | MuJoCo's import | converter | variants agree | "
        "worst pose err | worst inertia err | pass |",
        "|---|---|---:|---|---|---:|---:|---:|---|",
    ]
    groups: dict[tuple[str, str], list[Row]] = {}
    for row in rows:
        groups.setdefault((row.source, _group_key(row)), []).append(row)
    for (source, key), rs in groups.items():
        if len(rs) == 1:
            r = rs[0].result
            cells = [
                source,
                f"`{key}`",
                str(max(r.nbody - 1, 0)) if r.variants else "",
                _mujoco_cell(r),
                _ours_cell(r),
                _variants_cell(r),
                _err(r.pose_err),
                _err(r.inertia_err),
                "yes" if r.passed else "**no**",
            ]
        else:
            s = summary(rs)
            cells = [
                source,
                f"`{key}` ({len(rs)} files)",
                "",
                f"loads {s['mujoco_loads']}, refuses {s['mujoco_refuses']}",
                f"agrees {s['converts_and_agrees']}",
                str(s["variants_compared"]),
                _err(s["worst_pose_err"]),
                _err(s["worst_inertia_err"]),
                f"{s['passed']}/{len(rs)}",
            ]
        lines.append("| " + " | ".join(cells) + " |")
    for name, why in skipped.items():
        lines.append(f"| {name} | (not installed: `{why}`) | | | | | | | skipped |")
    s = summary(rows)
    lines += [
        "",
        f"{s['files']} files ({s['empty']} without a `<link>`): MuJoCo's import loads "
        f"{s['mujoco_loads']} robots, of which the converter converts and agrees with "
        f"{s['converts_and_agrees']}; of the {s['mujoco_refuses']} "
        f"MuJoCo refuses, the converter refuses {s['refused_by_both']} (an error naming the "
        f"element) and converts {s['converted_beyond_mujoco']}. {s['passed']} / {s['files']} "
        f"pass; {s['variants_compared']} variants compared; worst pose error "
        f"{_err(s['worst_pose_err'])}, worst inertia error {_err(s['worst_inertia_err'])} "
        f"(mujoco {mujoco.__version__}).",
    ]
    return "\n".join(lines) + "\n"


BEGIN = "<!-- corpus table: python -m scorpion_mjx.urdf2mjcf.corpus --write-doc -->"
END = "<!-- end of corpus table -->"


def write_doc(path: Path, table: str, ci: bool) -> None:
    """Put ``table`` between the BEGIN and END lines of ``path``, with the date and the
    versions it was measured with."""
    text = path.read_text()
    if BEGIN not in text or END not in text:
        raise SystemExit(f"{path}: no {BEGIN!r} ... {END!r} lines to write the table between")
    versions = ", ".join(f"{d} {_version(d)}" for d in ("mujoco", *SOURCES))
    stamp = (
        f"*Measured {time.strftime('%Y-%m-%d')} with {versions}{' (CI subset)' if ci else ''}.*\n\n"
    )
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    path.write_text(f"{head}{BEGIN}\n{stamp}{table}{END}{tail}")


def _version(dist: str) -> str:
    name = {"pybullet_data": "pybullet"}.get(dist, dist)
    try:
        return importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return "(not installed)"


def failures(rows: list[Row]) -> list[str]:
    """One line per mismatch of each row that does not pass."""
    out = []
    for row in rows:
        r = row.result
        if r.passed:
            continue
        if r.empty:
            out.append(f"{row.source}/{row.rel}: has no <link>, yet the converter converted it")
        elif r.mujoco_loads and not r.converts:
            out.append(
                f"{row.source}/{row.rel}: MuJoCo loads it, the converter refuses: {r.convert_error}"
            )
        elif not r.variants:
            out.append(f"{row.source}/{row.rel}: no variant compared: {r.skipped}")
        else:
            for v in r.variants:
                for m in v.mismatches[:3]:
                    out.append(f"{row.source}/{row.rel} [{v.variant.label}]: {m}")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m scorpion_mjx.urdf2mjcf.corpus",
        description="Convert every URDF of published robot packages and compare each with "
        "MuJoCo's own URDF import.",
    )
    ap.add_argument("--source", action="append", choices=sorted(SOURCES), help="(repeatable)")
    ap.add_argument("--ci", action="store_true", help="only the CI subset")
    ap.add_argument("--markdown", action="store_true", help="print the docs table")
    ap.add_argument("--json", help="write every row's details to this file")
    ap.add_argument(
        "--write-doc",
        metavar="MD",
        help=f"replace the table between the {BEGIN!r} and {END!r} lines of this markdown file",
    )
    ap.add_argument("--jobs", type=int, default=1, help="worker processes")
    ap.add_argument("--progress", action="store_true", help="one line per file on stderr")
    args = ap.parse_args(argv)
    names = args.source or list(SOURCES)
    skipped = {n: SOURCES[n].install for n in names if SOURCES[n].root() is None}
    rows = run(jobs_for([n for n in names if n not in skipped], args.ci), args.jobs, args.progress)
    if args.json:
        Path(args.json).write_text(
            json.dumps(
                [
                    {
                        "source": r.source,
                        "urdf": r.rel,
                        "seconds": round(r.seconds, 2),
                        **{
                            k: v
                            for k, v in dataclasses.asdict(r.result).items()
                            if k not in ("urdf", "variants")
                        },
                        "variants": [
                            {**dataclasses.asdict(v), "variant": v.variant.label}
                            for v in r.result.variants
                        ],
                    }
                    for r in rows
                ],
                indent=1,
            )
        )
    table = markdown(rows, skipped)
    if args.write_doc:
        write_doc(Path(args.write_doc), table, args.ci)
    if args.markdown:
        print(table, end="")
    else:
        s = summary(rows)
        print(json.dumps(s, indent=1))
        for name, why in skipped.items():
            print(f"skipped {name}: not installed ({why})")
    bad = failures(rows)
    for line in bad:
        print(f"FAIL {line}", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
