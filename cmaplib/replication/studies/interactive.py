"""The interactive notebook: one run, its parameters on sliders (JupyterLab)."""

from __future__ import annotations

from . import Study

__all__ = ["STUDY"]

STUDY = Study(name="interactive", title="Try it: one run with its parameters on sliders", order=40,
              notebooks=("interactive",))
