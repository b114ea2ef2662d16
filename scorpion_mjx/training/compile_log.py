"""What a run compiled and how long each piece took: JAX programs by name, MuJoCo Warp modules.

``CompileTimer`` (progress.py) sums JAX's compile time; this says *what* it was spent on, so
compile time can be cut where it is spent. Two sources:

* JAX logs "Finished tracing NAME", "Finished jaxpr to MLIR module conversion
  NAME" and "Finished XLA compilation of NAME" with their durations when ``jax_log_compiles``
  is on; a handler on those loggers (not propagated, so nothing more is printed) collects them.
  A program loaded from the persistent cache shows tracing and lowering but no XLA compile.
* MuJoCo Warp builds CUDA modules on first launch, outside JAX (so outside ``CompileTimer``);
  Warp prints one "Module NAME HASH load on device 'cuda:0' took T ms (compiled|cached)" line
  per module, which a tee on ``sys.stdout`` reads while still printing it.

JAX names the programs after the Python functions it traced, and Brax's training epoch traces
as ``_fun`` (a ``pmap``/``jit`` of a partial), so ``summary()`` groups them by *when* they
compiled, from marks the runner sets: before training (env init, the first eval), during the
first training epoch (the training step), after it (evals, recompiles); env reset / init by
name. It writes ``compile_log.json``.
"""

from __future__ import annotations

import json
import logging
import re
import sys
import threading
import time
from pathlib import Path
from typing import Any

_JAX_LOGGERS = ("jax._src.dispatch", "jax._src.interpreters.pxla", "jax._src.pjit")
_JAX_PATTERNS = (
    (
        "trace",
        re.compile(r"Finished tracing(?: \+ transforming)? (\S+?)(?: for \S+)? in ([\d.]+) sec"),
    ),
    ("lower", re.compile(r"Finished jaxpr to MLIR module conversion (\S+) in ([\d.]+) sec")),
    ("compile", re.compile(r"Finished XLA compilation of (\S+) in ([\d.]+) sec")),
)
_WARP_LINE = re.compile(
    r"Module (\S+)(?: [0-9a-f]{7})? load on device '([^']+)' took ([\d.]+) ms(.*)"
)

#: Marks (``CompileLog.mark``) that split a run into the windows ``group_of`` names.
TRAINING_START, FIRST_EPOCH_END = "training_start", "first_epoch_end"


def group_of(name: str, end: float, marks: dict[str, float]) -> str:
    """The reader-facing group of a JAX compile event that ended at ``end``."""
    base = name.split(".")[-1]
    if "reset" in base or "init" in base:
        return "env reset / init"
    start, first_end = marks.get(TRAINING_START), marks.get(FIRST_EPOCH_END)
    if start is None or end < start:
        return "before training (setup, first eval)"
    if first_end is None or end <= first_end:
        return "training step (first epoch)"
    return "after the first epoch (evals, recompiles)"


class _Handler(logging.Handler):
    def __init__(self, sink: CompileLog) -> None:
        super().__init__(level=logging.DEBUG)
        self.sink = sink

    def emit(self, record: logging.LogRecord) -> None:
        try:
            msg = record.getMessage()
        except Exception:  # noqa: BLE001 - never break the run over a log line
            return
        for phase, pat in _JAX_PATTERNS:
            m = pat.search(msg)
            if m:
                self.sink.add_jax(m.group(1), phase, float(m.group(2)))
                return


class _Tee:
    """A text stream that writes through and hands complete lines to a callback.

    Lines are assembled per thread: ``print`` writes a message and its newline in two calls,
    and MuJoCo Warp's module builds print from several threads at once
    (:mod:`scorpion_mjx.envs.warp_module_builds`), so one shared buffer would splice them."""

    def __init__(self, stream: Any, on_line: Any) -> None:
        self._stream, self._on_line = stream, on_line
        self._bufs: dict[int, str] = {}
        self._lock = threading.Lock()

    def write(self, text: str) -> int:
        tid = threading.get_ident()
        with self._lock:
            buf = self._bufs.pop(tid, "") + text
            *lines, rest = buf.split("\n")
            if rest:
                self._bufs[tid] = rest
        for line in lines:
            self._on_line(line)
        return self._stream.write(text)

    def flush(self) -> None:
        self._stream.flush()

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


class CompileLog:
    """Collects compile events while active (a context manager)."""

    def __init__(self) -> None:
        self.jax: list[dict[str, Any]] = []
        self.warp: list[dict[str, Any]] = []
        self._lock = threading.Lock()
        self._saved: list[tuple[logging.Logger, int, bool]] = []
        self._handler = _Handler(self)
        self._stdout = None
        self._log_compiles = None
        self.marks: dict[str, float] = {}

    def mark(self, name: str) -> None:
        """Record the time of a point of the run (first one of each name counts)."""
        self.marks.setdefault(name, time.monotonic())

    def add_jax(self, name: str, phase: str, seconds: float) -> None:
        with self._lock:
            self.jax.append({"name": name, "phase": phase, "s": seconds, "end": time.monotonic()})

    def _line(self, line: str) -> None:
        m = _WARP_LINE.search(line)
        if m:
            with self._lock:
                self.warp.append(
                    {
                        "module": m.group(1),
                        "device": m.group(2),
                        "s": float(m.group(3)) / 1000.0,
                        "compiled": "compiled" in m.group(4),
                        "end": time.monotonic(),
                        "thread": threading.current_thread().name,
                    }
                )

    def __enter__(self) -> CompileLog:
        import jax

        self._log_compiles = jax.config.jax_log_compiles
        jax.config.update("jax_log_compiles", True)
        for name in _JAX_LOGGERS:
            lg = logging.getLogger(name)
            self._saved.append((lg, lg.level, lg.propagate))
            lg.addHandler(self._handler)
            lg.propagate = False
            if lg.level == logging.NOTSET or lg.level > logging.WARNING:
                lg.setLevel(logging.WARNING)
        self._stdout = sys.stdout
        sys.stdout = _Tee(sys.stdout, self._line)
        return self

    def __exit__(self, *exc: Any) -> None:
        import jax

        if self._stdout is not None:
            sys.stdout = self._stdout
            self._stdout = None
        for lg, level, propagate in self._saved:
            lg.removeHandler(self._handler)
            lg.setLevel(level)
            lg.propagate = propagate
        self._saved.clear()
        if self._log_compiles is not None:
            jax.config.update("jax_log_compiles", self._log_compiles)

    def summary(self) -> dict[str, Any]:
        with self._lock:
            jax_events, warp = list(self.jax), list(self.warp)
        by_group: dict[str, dict[str, float]] = {}
        for e in jax_events:
            group = group_of(e["name"], e["end"], self.marks)
            g = by_group.setdefault(group, {"trace": 0.0, "lower": 0.0, "compile": 0.0})
            g[e["phase"]] += e["s"]
        for g in by_group.values():
            g["total"] = g["trace"] + g["lower"] + g["compile"]
        return {
            "jax_by_group_s": by_group,
            "jax_total_s": sum(e["s"] for e in jax_events),
            "jax_events": jax_events,
            "warp_modules": len(warp),
            "warp_compiled": sum(1 for w in warp if w["compiled"]),
            "warp_load_s": sum(w["s"] for w in warp),
            "warp_compile_s": sum(w["s"] for w in warp if w["compiled"]),
            "warp_events": warp,
        }

    def describe(self) -> str:
        s = self.summary()
        parts = [
            f"{g} {v['total']:.1f}s"
            for g, v in sorted(s["jax_by_group_s"].items(), key=lambda kv: -kv[1]["total"])
        ]
        text = "compile by program: " + (", ".join(parts) if parts else "nothing logged")
        if s["warp_modules"]:
            text += (
                f"; MuJoCo Warp modules: {s['warp_modules']} loaded in {s['warp_load_s']:.1f}s "
                f"({s['warp_compiled']} compiled, {s['warp_compile_s']:.1f}s)"
            )
        return text

    def write(self, path: str | Path) -> Path:
        path = Path(path)
        path.write_text(json.dumps(self.summary(), indent=2))
        return path
