"""Occupancy grids of buildings: generated ones for tests and examples, crops of real ones, specks removed.

A real map_server map (a SLAM result) is a grid of free, occupied and
unknown cells. :func:`generated_building` draws grids of the kinds a real
building gives, from a seed: rooms on a grid joined by doors (some
narrow), islands (pillars, furniture) inside rooms, clutter (single
occupied cells, the specks a SLAM map keeps), and optionally free space
that runs out to the image border. :func:`crop` cuts a window out of a
map_server map, :func:`remove_specks` drops occupied components smaller
than an area (``load_world(..., min_obstacle_area=A)``), and
:func:`write_grid` writes any free mask as a map_server YAML and PGM.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import ndimage

from ..errors import InputError
from ..formats.map_server import FREE, OCCUPIED, UNKNOWN, grid_image, read_grid, write_grid
from ..parameters import check

__all__ = ["generated_building", "remove_specks", "crop", "building_file", "grid_image", "write_grid", "FREE",
           "OCCUPIED", "UNKNOWN", "FALLBACK"]


def generated_building(*, seed: int = 0, rooms=(3, 2), room_cells: int = 40, wall_cells: int = 2,
                       door_cells=(6, 14), islands: int = 2, specks: int = 20, open_border: bool = False,
                       unknown_margin: int = 4) -> np.ndarray:
    """A building's free mask (row 0 at the top, as an image): rooms, doors, islands, clutter.

    Parameters
    ----------
    seed : int
    rooms : (int, int)
        Rooms across and down.
    room_cells, wall_cells : int
        A room's inside and a wall's thickness [cells].
    door_cells : (int, int)
        Least and most door width [cells]; each pair of neighbouring rooms
        on a random spanning tree gets a door, and a third of the others too.
    islands : int
        Occupied rectangles (2-8 cells a side) inside each room of 20 cells or more, away from its walls.
    specks : int
        Single occupied cells scattered over the free space (SLAM clutter).
    open_border : bool
        Free space runs out of one room to the image border (no margin there).
    unknown_margin : int
        Cells of occupied border around the building [cells].

    Returns
    -------
    ndarray of bool
        True where free.
    """
    rng = np.random.default_rng(seed)
    across, down = (int(r) for r in rooms)
    pitch = room_cells + wall_cells
    height, width = down * pitch + wall_cells + 2 * unknown_margin, across * pitch + wall_cells + 2 * unknown_margin
    free = np.zeros((height, width), dtype=bool)
    corner = lambda i, j: (unknown_margin + wall_cells + j * pitch, unknown_margin + wall_cells + i * pitch)  # noqa: E731
    for i in range(across):
        for j in range(down):
            row, col = corner(i, j)
            free[row:row + room_cells, col:col + room_cells] = True
    # doors: a random spanning tree of the rooms' grid, and a third of the other neighbour pairs
    pairs = [((i, j), (i + 1, j)) for i in range(across - 1) for j in range(down)]
    pairs += [((i, j), (i, j + 1)) for i in range(across) for j in range(down - 1)]
    order = rng.permutation(len(pairs))
    group = {(i, j): (i, j) for i in range(across) for j in range(down)}

    def root(room):
        while group[room] != room:
            room = group[room]
        return room

    for k in order:
        a, b = pairs[k]
        joined = root(a) != root(b)
        if joined:
            group[root(a)] = root(b)
        if joined or rng.random() < 1 / 3:
            _door(free, corner(*a), b[0] > a[0], room_cells, wall_cells, int(rng.integers(*door_cells, endpoint=True)),
                  rng)
    for i in range(across):
        for j in range(down):
            row, col = corner(i, j)
            for _ in range(islands if room_cells >= 20 else 0):  # (a small room keeps no island)
                h, w = rng.integers(2, 9, size=2)
                r, c = rng.integers(4, room_cells - 4 - 8, size=2)
                free[row + r:row + r + h, col + c:col + c + w] = False
    if open_border:  # a corridor from the first room out to the left edge of the image
        row, col = corner(0, 0)
        mid = row + room_cells // 2
        free[mid - 3:mid + 3, :col] = True
    cells = np.argwhere(free)
    for r, c in cells[rng.choice(len(cells), size=min(specks, len(cells)), replace=False)]:
        free[r, c] = False
    return free


def _door(free, corner, horizontal: bool, room_cells: int, wall_cells: int, width: int, rng) -> None:
    """Open a door of ``width`` cells in the wall after the room at ``corner`` (right of it, or below)."""
    row, col = corner
    width = min(width, room_cells - 2)
    offset = int(rng.integers(1, max(1, room_cells - width - 1), endpoint=True))
    if horizontal:
        free[row + offset:row + offset + width, col + room_cells:col + room_cells + wall_cells] = True
    else:
        free[row + room_cells:row + room_cells + wall_cells, col + offset:col + offset + width] = True


def remove_specks(free: np.ndarray, resolution: float, min_area: float) -> tuple[np.ndarray, int]:
    """The free mask with every occupied component smaller than ``min_area`` [m^2] made free, and their number.

    Components are 8-connected non-free cells that do not touch the image
    border (what touches it is the outside of the building, not a speck).
    """
    check("parameters", "min_obstacle_area", min_area)
    labels, count = ndimage.label(~free, structure=np.ones((3, 3), dtype=bool))
    if count == 0 or min_area == 0:
        return free, 0
    area = np.bincount(labels.ravel(), minlength=count + 1) * resolution ** 2
    border = np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]]))
    small = area < min_area
    small[0] = False
    small[border] = False
    return free | small[labels], int(small.sum())


def crop(free: np.ndarray, origin, resolution: float, box) -> tuple[np.ndarray, tuple[float, float]]:
    """The part of a free mask inside ``box`` = (min x, min y, max x, max y) [m], and its origin.

    ``origin`` is the map's (x, y) of the lower-left corner of the image
    (map_server's), rows counted from the top as in the image.
    """
    height, width = free.shape
    ox, oy = origin
    x0, y0, x1, y1 = box
    c0 = int(np.clip(np.floor((x0 - ox) / resolution), 0, width))
    c1 = int(np.clip(np.ceil((x1 - ox) / resolution), 0, width))
    r1 = int(np.clip(height - np.floor((y0 - oy) / resolution), 0, height))
    r0 = int(np.clip(height - np.ceil((y1 - oy) / resolution), 0, height))
    if c1 <= c0 or r1 <= r0:
        raise InputError("parameters", "box", tuple(box), "does not overlap the map")
    return free[r0:r1, c0:c1], (ox + c0 * resolution, oy + (height - r1) * resolution)


#: The generated building standing in for an absent map: 0.1 m cells, 5 m rooms, doors of 0.9-1.4 m
#: (a robot of 0.25 m radius passes every one with 0.4 m to spare or more).
FALLBACK = {"resolution": 0.1, "room_cells": 50, "wall_cells": 2, "door_cells": (9, 14), "islands": 2, "specks": 30}


def building_file(path, directory, box=None, rooms=(3, 2), seed: int = 0) -> tuple[str, str]:
    """A map_server YAML to study, and what it is: ``path``, a window of it, or a generated building.

    With ``box`` (min x, min y, max x, max y) [m] the window of the map is
    written into ``directory``; when ``path`` does not exist (the real maps
    are data beside the project, not in it), a :func:`generated_building`
    with ``rooms`` (``FALLBACK``'s sizes) is written there instead.
    """

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    if path and Path(path).exists():
        if box is None:
            return str(path), Path(path).stem
        free, resolution, origin = read_grid(path)
        part, corner = crop(free, origin, resolution, box)
        name = f"{Path(path).stem}_crop"
        written, _ = write_grid(grid_image(part), directory / f"{name}.yaml", resolution, corner,
                                f"cmaplib: the window {tuple(box)} [m] of {Path(path).name}")
        return str(written), f"{Path(path).stem}, the window x {box[0]:g}-{box[2]:g} m, y {box[1]:g}-{box[3]:g} m"
    options = {k: v for k, v in FALLBACK.items() if k != "resolution"}
    free = generated_building(seed=seed, rooms=tuple(rooms), **options)
    written, _ = write_grid(grid_image(free), directory / "generated_building.yaml", FALLBACK["resolution"],
                            comment=f"cmaplib: generated_building(seed={seed}, rooms={tuple(rooms)})")
    return str(written), f"a generated building ({rooms[0]} x {rooms[1]} rooms; {path or 'no map'} is absent)"
