"""The summary notebook: the claims table, the checks table and the rules, written from every other table."""

from __future__ import annotations

from . import Study

__all__ = ["STUDY"]

STUDY = Study(name="summary", title="Summary: every claim of the paper, beside ours", order=50,
              notebooks=("summary",))
