"""Fig. 2: false joining at three alphas, and the forced split that corrects it (4.2.4)."""

from __future__ import annotations

from . import Study

__all__ = ["STUDY"]

STUDY = Study(name="false_joining", title="Fig. 2: false joining", order=2, notebooks=("fig02_false_joining",))
