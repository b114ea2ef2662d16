"""Mesh files: resolve URDF mesh URIs and turn them into MJCF mesh assets.

Binary STL and OBJ files are copied as they are (a binary STL is checked first: MuJoCo's reader
would otherwise fail inside the compiled model); ASCII STL and the other formats trimesh reads
(DAE, PLY, ...) are converted to binary STL. Asset file names are deterministic: the source
file's stem (made safe), with a numeric suffix when two different sources share a stem.
"""

from __future__ import annotations

import functools
import re
import struct
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from scorpion_mjx.urdf2mjcf.errors import URDFConversionError

NATIVE = (".stl", ".obj")
#: MuJoCo's STL reader refuses files with more faces than this (stl_decoder, MuJoCo 4.1).
MAX_STL_FACES = 200_000


def _search(rel: str, search_path: Sequence[str]) -> list[Path]:
    out = []
    for d in search_path:
        out.append(Path(d) / rel)
        out.append(Path(d) / Path(rel).name)
    return out


def resolve_mesh(
    uri: str,
    urdf_dir: Path,
    package_dirs: dict[str, str],
    where: str,
    search_path: Sequence[str] = (),
) -> Path:
    """``package://pkg/rest``: ``package_dirs[pkg]``, else a folder named ``pkg`` in the URDF's
    folder or any ancestor (or an ancestor itself named ``pkg``). ``file://`` and plain paths:
    relative to the URDF's folder. Either way, if not found there: each folder ``d`` of
    ``search_path`` as ``d/rest`` then ``d/<file name>``."""
    if uri.startswith("package://"):
        rest = uri[len("package://") :]
        pkg, _, sub = rest.partition("/")
        candidates: list[Path] = []
        if pkg in package_dirs:
            candidates.append(Path(package_dirs[pkg]) / sub)
        d = urdf_dir.resolve()
        for anc in (d, *d.parents):
            if anc.name == pkg:
                candidates.append(anc / sub)
            candidates.append(anc / pkg / sub)
        candidates += _search(rest, search_path) + _search(sub, search_path)
        for c in candidates:
            if c.is_file():
                return c
        searched = ", the mesh search path" if search_path else ""
        raise URDFConversionError(
            f"{where}: mesh '{uri}' not found (package '{pkg}' searched in package_dirs, the "
            f"URDF's folder and its ancestors{searched})"
        )
    p = uri[len("file://") :] if uri.startswith("file://") else uri
    path = Path(p)
    if not path.is_absolute():
        path = urdf_dir / path
    if path.is_file():
        return path
    if not Path(p).is_absolute():
        for c in _search(p, search_path):
            if c.is_file():
                return c
    also = f" and in the mesh search path {list(search_path)}" if search_path else ""
    raise URDFConversionError(f"{where}: mesh file '{uri}' not found (looked at {path}{also})")


def _safe(stem: str) -> str:
    s = re.sub(r"[^A-Za-z0-9_.-]", "_", stem)
    return s or "mesh"


@dataclass
class MeshAsset:
    name: str  # MJCF <mesh name>
    file: str  # file name under the mesh folder
    scale: tuple[float, float, float]
    shell: bool = False  # flat / open mesh: MuJoCo needs inertia="shell" to compile it


@dataclass
class MeshLibrary:
    """Collects mesh assets in first-use order; one file per source, one <mesh> per
    (source, scale)."""

    files: dict[str, bytes] = field(default_factory=dict)  # asset file name -> bytes
    _by_source: dict[Path, str] = field(default_factory=dict)  # source -> asset file
    meshes: list[MeshAsset] = field(default_factory=list)
    _by_key: dict[tuple[str, tuple[float, ...]], MeshAsset] = field(default_factory=dict)
    _names: set[str] = field(default_factory=set)
    users: dict[str, list[str]] = field(default_factory=dict)  # mesh name -> URDF elements
    sources: dict[str, Path] = field(default_factory=dict)  # asset file -> source file

    def _file_for(self, src: Path, where: str) -> str:
        src = src.resolve()
        if src in self._by_source:
            return self._by_source[src]
        ext = src.suffix.lower()
        data = src.read_bytes()
        if ext == ".stl" and not _is_binary_stl(data, src, where):
            data = convert_to_stl(src, where)  # ASCII STL: MuJoCo reads binary STL only
        elif ext not in NATIVE:
            data = convert_to_stl(src, where)
            ext = ".stl"
        for existing, blob in self.files.items():  # identical bytes: share one file
            if blob == data and existing.endswith(ext):
                self._by_source[src] = existing
                return existing
        stem = _safe(src.stem)
        fname = f"{stem}{ext}"
        i = 1
        while fname in self.files:
            fname = f"{stem}_{i}{ext}"
            i += 1
        self.files[fname] = data
        self._by_source[src] = fname
        self.sources[fname] = src
        return fname

    def reencode(self, asset: MeshAsset, where: str) -> bool:
        """Replace an OBJ asset's file by trimesh's STL of it (for an OBJ MuJoCo's decoder
        refuses); False if the asset is not an OBJ copied as it was."""
        old = asset.file
        if not old.lower().endswith(".obj") or old not in self.sources:
            return False
        data = convert_to_stl(self.sources[old], where)
        stem, fname, i = Path(old).stem, f"{Path(old).stem}.stl", 1
        while fname in self.files:
            fname = f"{stem}_{i}.stl"
            i += 1
        del self.files[old]
        self.files[fname] = data
        self.sources[fname] = self.sources.pop(old)
        for m in self.meshes:
            if m.file == old:
                m.file = fname
        return True

    def add(self, src: Path, scale, where: str) -> MeshAsset:
        fname = self._file_for(src, where)
        sc = tuple(float(s) for s in scale)
        if len(sc) == 1:
            sc = sc * 3
        key = (fname, sc)
        if key in self._by_key:
            self.users[self._by_key[key].name].append(where)
            return self._by_key[key]
        base = Path(fname).stem
        name = base
        i = 1
        while name in self._names:
            name = f"{base}_{i}"
            i += 1
        self._names.add(name)
        asset = MeshAsset(name=name, file=fname, scale=sc)  # type: ignore[arg-type]
        self._by_key[key] = asset
        self.meshes.append(asset)
        self.users[name] = [where]
        return asset


def _is_binary_stl(data: bytes, src: Path, where: str) -> bool:
    """True for a well-formed binary STL, False for an ASCII one; raise for a corrupt file."""
    head = data[:512].lstrip()
    if head.startswith(b"solid") and b"facet" in data[:4096]:
        n = struct.unpack("<I", data[80:84])[0] if len(data) >= 84 else -1
        if len(data) != 84 + 50 * n:  # ASCII (a binary header may start with "solid" too)
            return False
    if len(data) < 84:
        raise URDFConversionError(
            f"{where}: mesh '{src.name}' is not a valid STL file ({len(data)} bytes, shorter "
            "than a binary STL header)"
        )
    n = struct.unpack("<I", data[80:84])[0]
    if len(data) != 84 + 50 * n:
        raise URDFConversionError(
            f"{where}: mesh '{src.name}' is not a valid STL file (binary header says {n} "
            f"triangles, so {84 + 50 * n} bytes, but the file has {len(data)})"
        )
    if not 1 <= n <= MAX_STL_FACES:
        raise URDFConversionError(
            f"{where}: mesh '{src.name}' has {n} triangles; MuJoCo reads STL files with 1 to "
            f"{MAX_STL_FACES}"
        )
    return True


def convert_to_stl(src: Path, where: str) -> bytes:
    """Read any mesh format trimesh knows and return it as binary STL bytes (cached per file
    version: reading a DAE is slow, and one robot often uses a file many times)."""
    st = src.stat()
    try:
        return _convert_cached(str(src.resolve()), st.st_mtime_ns, st.st_size)
    except URDFConversionError as e:
        raise URDFConversionError(f"{where}: {e}") from None


@functools.lru_cache(maxsize=256)
def _convert_cached(path: str, mtime_ns: int, size: int) -> bytes:
    import trimesh

    src = Path(path)

    try:
        mesh = trimesh.load(str(src), force="mesh")
    except Exception as e:
        msg = " ".join(str(e).split()) or type(e).__name__
        kind = src.suffix.lstrip(".").upper() or "mesh"
        raise URDFConversionError(
            f"cannot read mesh '{src.name}': not a valid {kind} file ({msg[:200]})"
        ) from None
    if not isinstance(mesh, trimesh.Trimesh) or mesh.is_empty or len(mesh.faces) == 0:
        raise URDFConversionError(f"mesh '{src.name}' has no triangles")
    data = mesh.export(file_type="stl")
    return bytes(data)
