"""The one error type for bad input: it names the file, the field and the value."""

from __future__ import annotations

__all__ = ["InputError"]


class InputError(ValueError):
    """Bad input, reported as one line: ``SOURCE: FIELD = VALUE: REASON``.

    Parameters
    ----------
    source : str
        The file (or ``"parameters"`` / ``"arguments"``) the value came from.
    field : str
        Where in it, e.g. ``"features[2].properties.role"``.
    value : object
        The offending value (shortened when long).
    reason : str
        What is wrong with it.
    """

    def __init__(self, source: str, field: str, value, reason: str):
        reason = " ".join(str(reason).split())  # one line, whatever a library's message held
        self.source, self.field, self.value, self.reason = source, field, value, reason
        shown = " ".join(repr(value).split())
        if len(shown) > 80:
            shown = shown[:77] + "..."
        super().__init__(f"{source}: {field} = {shown}: {reason}")
