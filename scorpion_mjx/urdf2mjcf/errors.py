"""The one exception type the converter raises for bad input or bad configuration, and the
collector that decides, for input MuJoCo's own URDF import accepts but a careful reader would
question, whether it is a warning (default) or an error (strict mode)."""

from __future__ import annotations

from dataclasses import dataclass, field


class URDFConversionError(ValueError):
    """A URDF or a conversion config cannot be converted; the message names the element."""


@dataclass
class Issues:
    """Warnings of one conversion. :meth:`lenient` is for input that MuJoCo's importer (or
    PyBullet) accepts with a documented interpretation: in strict mode it raises, otherwise
    the interpretation is applied and the message becomes a warning."""

    strict: bool = False
    warnings: list[str] = field(default_factory=list)

    def warn(self, msg: str) -> None:
        """Something the converter did that the user should know (never an error)."""
        self.warnings.append(msg)

    def lenient(self, msg: str, fix: str) -> None:
        """Raise ``msg`` in strict mode; else record ``msg; fix`` as a warning."""
        if self.strict:
            raise URDFConversionError(f"{msg} (strict mode)")
        self.warnings.append(f"{msg}; {fix}")
