"""The simulator: worlds, their configuration spaces, and the controllers that explore them (Sections 4.2, 5.2).

``world`` reads a world (GeoJSON, or a map_server grid of a real building,
``floorplan`` its grids: generated buildings, windows, specks removed);
``space`` is the disc's configuration space and ``car`` and ``cspace3d`` the
rectangular car's; ``controllers`` the random and the wall-following
controllers and the contact models; ``synthetic`` streams along known curves;
``explore/`` the exploring controller (beyond the paper), which identifies as
it goes. The simulator never draws.
"""

from ..paper import DEFAULTS
from .car import CarSpace, RandomCarController
from .controllers import (
    CONTACT_MODELS,
    CONTROLLERS,
    Controller,
    RandomController,
    WallFollowingController,
    controller_class,
    make_controller,
)
from .explore import Explorer, ExploringController
from .space import ConfigurationSpace, configuration_space
from .world import World, load_world, world_from_grid


def robot_space(world: World, *, dof: int = 2, robot_radius: float = DEFAULTS["robot_radius"]):
    """The configuration space of the paper's robots in ``world``, from the start the world holds.

    ``dof=2``: the disc of ``robot_radius`` (Sections 2-4,
    :func:`configuration_space`); ``dof=3``: the rectangular car of Section 5
    (:class:`CarSpace`, theta = 0 at the start). Both spaces follow one
    protocol (``world``, ``start``, ``dimension``, ``period``,
    ``is_free(configurations)``, ``to_identification``), and
    :func:`make_controller` builds a controller for either.
    """
    return CarSpace(world) if dof == 3 else configuration_space(world, robot_radius)

__all__ = [
    "World",
    "load_world",
    "world_from_grid",
    "ConfigurationSpace",
    "configuration_space",
    "CarSpace",
    "robot_space",
    "RandomCarController",
    "Controller",
    "RandomController",
    "WallFollowingController",
    "Explorer",
    "ExploringController",
    "CONTROLLERS",
    "CONTACT_MODELS",
    "controller_class",
    "make_controller",
]
