"""The export package's error, below every module that raises it (no import cycles)."""


class ExportError(ValueError):
    """An export that cannot be done: unknown format, unwritable path, missing package."""
