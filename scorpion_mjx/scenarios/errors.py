"""The scenarios' error, below every module that raises it (no import cycles)."""


class ScenarioError(ValueError):
    """A scenario with a bad parameter, an unknown name or an impossible combination."""
