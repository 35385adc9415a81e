"""The interactive notebook's parts: identify a stream with every candidate recorded, show one step, the widgets.

:func:`identify_recorded` runs a simulation (the disc's, or the car's in
room3dof) and identifies it keeping each step's candidates
(``record="candidates"``); :func:`show_step` draws the model after a step (the
car's polygons projected on x-y) and lists the candidate operations with their
f_err (Eq. 4, the argmin of Eq. 7 marked); :func:`controls` builds the
JupyterLab widgets.
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from ..method.identify import ConstraintIdentifier
from ..method.operations import OPERATION_SETS
from ..method.primitives import primitive_sets_of_dimension
from ..paper import DIMENSION_DEFAULTS
from ..sim import CONTACT_MODELS, CONTROLLERS
from .experiment import RunSettings, simulate
from .plotting import step_figure

__all__ = ["Recorded", "identify_recorded", "step_candidates", "show_step", "controls"]

#: The worlds the widgets offer, and the car's (Section 5), where a polygon kind takes it.
WORLDS = ["fig1_office", "fig2_false_join", "aaai1994", "nmah"]
CAR_WORLD = "room3dof"


@dataclass
class Recorded:
    """A simulated stream and its identification with every candidate recorded."""

    settings: RunSettings
    space: object
    stream: object
    identifier: ConstraintIdentifier


def identify_recorded(environment, controller, contact_model, points, seed, primitives, operations, alpha,
                      beta, dof: int = 2) -> Recorded:
    """Simulate the settings' stream and identify it, recording each step's candidates and their f_err.

    ``dof=3`` drives the car (Section 5; ``primitives`` a polygon kind, ``operations`` ``"table2"``).
    """
    settings = RunSettings(environment, points=points, seed=seed, controller=controller, contact_model=contact_model,
                           primitives=primitives, operations=operations, alpha=alpha, beta=beta, dof=dof)
    space = settings.space()
    stream = simulate(settings, space)
    identifier = ConstraintIdentifier(**settings.identifier_options(), record="candidates")
    identifier.fit(space.to_identification(stream.points), stream.directions, stream.paths)
    return Recorded(settings, space, stream, identifier)


def step_candidates(recorded: Recorded, step: int) -> pd.DataFrame:
    """The candidate operations of step ``step`` (1-based) with their f_err, the chosen one marked, least first."""
    record = recorded.identifier.history_[step - 1]
    candidates = pd.DataFrame({"operation": list(record.candidates), "f_err": list(record.candidates.values())})
    candidates["chosen"] = candidates["operation"] == record.operation
    return candidates.sort_values("f_err").reset_index(drop=True)


def show_step(recorded: Recorded, step: int):
    """Draw the model after step ``step`` (the stream's first ``step`` points identified again) and list its candidates.

    Returns the figure and the candidates (:func:`step_candidates`).
    """
    settings, stream = recorded.settings, recorded.stream
    points = recorded.space.to_identification(stream.points[:step])
    replay = ConstraintIdentifier(**settings.identifier_options())
    replay.fit(points, stream.directions[:step], stream.paths[:step])
    record = recorded.identifier.history_[step - 1]
    return (step_figure(recorded.space, replay.model_, points, record, seed=settings.seed),
            step_candidates(recorded, step))


def controls(recorded: Recorded, step: int):
    """The widgets: settings and an "identify" button, then a step slider that shows each step (JupyterLab)."""
    import ipywidgets as widgets
    import matplotlib.pyplot as plt
    from IPython.display import display

    state = {"recorded": recorded}
    settings = recorded.settings

    def identify(environment, primitives, operations, **kwargs):
        dof = 3 if primitives in primitive_sets_of_dimension(3) else 2  # (the car's: its world and Table 2)
        operations = DIMENSION_DEFAULTS[3]["operations"] if dof == 3 else operations
        state["recorded"] = identify_recorded(CAR_WORLD if dof == 3 else environment, primitives=primitives,
                                              operations=operations, dof=dof, **kwargs)

    def show(step):
        shown = state["recorded"]
        figure, candidates = show_step(shown, min(step, len(shown.identifier.history_)))
        display(figure, candidates)
        plt.close(figure)  # (shown: the next step draws a new one)

    whole = {"style": {"description_width": "initial"}}  # (a label as wide as its words, never cut)
    wide = {**whole, "layout": widgets.Layout(width="32em")}
    settings_panel = widgets.interactive(
        identify, {"manual": True, "manual_name": "identify"},
        environment=widgets.Dropdown(options=WORLDS, value=settings.environment if settings.dof == 2 else WORLDS[0],
                                     description="world", **whole),
        controller=widgets.Dropdown(options=sorted(CONTROLLERS), value=settings.controller,
                                    description="controller", **whole),
        contact_model=widgets.Dropdown(options=list(CONTACT_MODELS), value=settings.contact_model,
                                       description="contact model", **whole),
        points=widgets.IntSlider(value=settings.points, min=10, max=2000, step=10, description="constrained points",
                                 **wide),
        seed=widgets.IntText(value=settings.seed, description="seed", **whole),
        primitives=widgets.Dropdown(options=[*primitive_sets_of_dimension(2), *primitive_sets_of_dimension(3)],
                                    value=settings.primitives, description="primitives (a polygon kind: the car)",
                                    **whole),
        operations=widgets.Dropdown(options=[k for k in OPERATION_SETS if len(k) == 1],
                                    value=settings.operations if settings.dof == 2 else "E",
                                    description="operation set (Table 1)", **whole),
        alpha=widgets.FloatLogSlider(value=settings.alpha, base=10, min=-4, max=-1, step=0.1, description="alpha [m]",
                                     readout_format=".4f", **wide),
        beta=widgets.FloatLogSlider(value=settings.beta, base=10, min=-3, max=0, step=0.1, description="beta",
                                    readout_format=".3f", **wide),
    )
    slider = widgets.interactive(show, step=widgets.IntSlider(value=step, min=1, max=settings.points,
                                                              description="step (the point shown)", **wide))
    return widgets.VBox([settings_panel, slider])
