"""xacro input: ``robot.urdf.xacro`` (with ``name:=value`` arguments) -> URDF text.

Uses the PyPI ``xacro`` package (ROS's xacro, installable without ROS: ``pip install
'scorpion_mjx[xacro]'``). ``$(find pkg)`` resolves through the converter's ``package_dirs``,
then a folder named ``pkg`` in the file's folder or an ancestor (the ``package://`` rules), so
no ROS installation is needed either.
"""

from __future__ import annotations

import contextlib
import importlib.util
from collections.abc import Iterator
from pathlib import Path

from scorpion_mjx.urdf2mjcf.errors import URDFConversionError

XACRO_SUFFIXES = (".xacro",)


def is_xacro(path: str | Path) -> bool:
    """True for ``*.xacro`` files (``robot.urdf.xacro``, ``robot.xacro``)."""
    return Path(path).suffix.lower() in XACRO_SUFFIXES


def xacro_available() -> bool:
    return importlib.util.find_spec("xacro") is not None


def parse_xacro_args(items: list[str]) -> dict[str, str]:
    """``["name:=value", ...]`` -> dict; raises naming a malformed item."""
    out = {}
    for item in items:
        name, sep, value = item.partition(":=")
        if not sep or not name:
            raise URDFConversionError(f"xacro argument {item!r} is not of the form name:=value")
        out[name] = value
    return out


def _find_package(pkg: str, start: Path, package_dirs: dict[str, str]) -> str:
    if pkg in package_dirs:
        return str(Path(package_dirs[pkg]).resolve())
    d = start.resolve()
    for anc in (d, *d.parents):
        if anc.name == pkg:
            return str(anc)
        if (anc / pkg).is_dir():
            return str(anc / pkg)
    raise URDFConversionError(
        f"xacro: $(find {pkg}): package '{pkg}' not found (give it in package_dirs / "
        f"--package {pkg}=DIR)"
    )


@contextlib.contextmanager
def _find_resolver(start: Path, package_dirs: dict[str, str]) -> Iterator[None]:
    from xacro import substitution_args

    saved = substitution_args._eval_find
    substitution_args._eval_find = lambda pkg: _find_package(pkg, start, package_dirs)
    try:
        yield
    finally:
        substitution_args._eval_find = saved


def run_xacro(path: str | Path, args: dict[str, str], package_dirs: dict[str, str]) -> bytes:
    """Expand a xacro file to URDF bytes; errors name the file and xacro's reason."""
    path = Path(path)
    if not path.is_file():
        raise URDFConversionError(f"xacro file not found: {path}")
    if not xacro_available():
        raise URDFConversionError(
            f"{path.name} is a xacro file; install the xacro package to read it "
            "(pip install 'scorpion_mjx[xacro]')"
        )
    import xacro

    try:
        with _find_resolver(path.parent, package_dirs):
            doc = xacro.process_file(str(path), mappings=dict(args))
    except URDFConversionError:
        raise
    except Exception as e:  # xacro's own exceptions (XacroException, ArgException, ...)
        msg = " ".join(str(e).split()) or type(e).__name__
        if type(e).__name__ == "ArgException":
            msg = f"undefined argument {msg} (give it as --xacro-arg {msg}:=VALUE)"
        raise URDFConversionError(f"xacro cannot expand {path.name}: {msg}") from None
    return doc.toprettyxml(indent="  ", encoding="utf-8")
