"""Section 2's claim measured: the bumper against a range sensor on the same robot in the same world.

The paper assumes a bumper and says that "a range sensor could be used with minimum distance requirement
without changing the results presented here" (Section 2). :func:`sensor_comparison` drives the random
controller of Figs. 3 and 4 with the bumper (its constrained points, a contact model), then drives the
same controller with a simulated laser (:func:`cmaplib.sim.range_sensor.scans_along_path`) and turns
its scans into the constraint on a robot that keeps its own radius from what the laser saw
(:func:`cmaplib.formats.range_streams.scan_stream` with ``min_distance`` = the radius): the very
constraint the bumper reports. Both streams are identified with the same settings and measured against
the same true constraints, at the same number of constrained points and at the same distance travelled.
"""

from __future__ import annotations

import dataclasses

import pandas as pd

from ..formats.range_streams import scan_stream
from ..sim.range_sensor import scans_along_path
from .experiment import RunSettings, run_identification

__all__ = ["sensor_comparison", "SENSOR_COLUMNS"]

#: The numbers of each run the comparison keeps.
SENSOR_COLUMNS = ("primitives", "coverage_percent", "precision_percent", "map_bytes", "map_bytes_compact",
                  "f_err", "truth_primitives", "truth_f_err", "truth_coverage_percent", "coverage_ceiling_percent",
                  "truth_single_points", "pieces_reached", "constraint_pieces", "forced_splits")


def sensor_comparison(settings: RunSettings, *, scan_every: float = 10.0, beams: int = 180, max_range: float = 8.0,
                      noise_std: float = 0.0, decimation: str = "cell", memo: dict | None = None
                      ) -> tuple[pd.DataFrame, dict]:
    """The bumper's run of ``settings`` beside the range sensor's, at its points and at its distance.

    Parameters
    ----------
    settings : RunSettings
        The bumper's run (world, points, seed, contact model, alpha, ...); the range sensor's use the same
        world, seed, robot and identifier.
    scan_every : float
        The laser scans every this many metres of the path [m].
    beams : int
        Beams over 180 degrees (1 degree apart for 180).
    max_range : float
        The laser's maximum range [m] (an indoor laser's 8 m by default).
    noise_std : float
        The laser's range noise [m].
    decimation : str
        Of the range stream (:func:`~cmaplib.formats.range_streams.scan_stream`): ``"cell"`` keeps the first
        point in each cell of side eps, so that a wall seen from many scans is not thousands of points.
    memo : dict, optional
        Kept across calls: the range sensor's runs of a call whose settings differ only in the bumper's
        contact model and whose bumper travelled as far (the contact models move the robot alike, so the laser
        takes the same scans) are those of the earlier call, not run again.

    Returns
    -------
    table : DataFrame
        One row per sensor and budget: ``bumper_model`` (the bumper's contact model, whose distance the range
        sensor's "same distance" travels), ``sensor`` ("bumper", "range sensor"), ``budget`` ("its own", "same
        points", "same distance"), ``points``, ``travelled`` [m], ``scans`` and :data:`SENSOR_COLUMNS`.
    maps : dict
        (sensor, budget) -> (model, stream), for the figure.
    """
    space = settings.space()
    rows, maps = [], {}

    def keep(sensor, budget, run_settings, stream, scans):
        found, identifier, stream = run_identification(run_settings, stream=stream, space=space)
        row = found[-1]
        maps[(sensor, budget)] = (identifier.model_, stream)
        rows.append({"environment": settings.environment, "seed": settings.seed, "alpha": settings.alpha,
                     "bumper_model": settings.contact_model,
                     "sensor": sensor, "budget": budget, "points": len(stream),
                     "travelled": float(stream.travelled[-1]) if len(stream) else 0.0, "scans": scans,
                     **{k: row.get(k) for k in SENSOR_COLUMNS}})

    keep("bumper", "its own", settings, None, 0)
    travelled = rows[-1]["travelled"]
    shared = {k: v for k, v in dataclasses.asdict(settings).items() if k != "contact_model"}
    key = (repr(shared), travelled, scan_every, beams, max_range, noise_std, decimation)
    if memo is not None and key in memo:
        ranged_rows, ranged_maps = memo[key]
        rows += [{**row, "bumper_model": settings.contact_model} for row in ranged_rows]
        return pd.DataFrame(rows), {**maps, **ranged_maps}
    scans = scans_along_path(space, distance=travelled, every=scan_every, seed=settings.seed, beams=beams,
                             max_range=max_range, noise_std=noise_std, robot_radius=space.robot_radius,
                             step=settings.step)
    ranged = scan_stream(scans, min_distance=space.robot_radius, eps=settings.eps, decimation=decimation,
                         travelled=[s.time for s in scans])  # (a scan's time is its distance along the path)
    head = ranged.head(min(settings.points, len(ranged)))
    keep("range sensor", "same points", dataclasses.replace(settings, points=len(head)), head, len(scans))
    keep("range sensor", "same distance", dataclasses.replace(settings, points=len(ranged)), ranged, len(scans))
    if memo is not None:
        memo[key] = (rows[1:], {k: v for k, v in maps.items() if k[0] == "range sensor"})
    return pd.DataFrame(rows), maps
