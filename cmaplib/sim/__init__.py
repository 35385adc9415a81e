"""The simulator: worlds, their configuration spaces, and the controllers that explore them."""

from .controllers import (
    CONTACT_MODELS,
    CONTROLLERS,
    Controller,
    RandomController,
    WallFollowingController,
    make_controller,
)
from .explore import Explorer, ExploringController
from .space import ConfigurationSpace, configuration_space
from .world import World, load_world, world_from_grid

__all__ = [
    "World",
    "load_world",
    "world_from_grid",
    "ConfigurationSpace",
    "configuration_space",
    "Controller",
    "RandomController",
    "WallFollowingController",
    "Explorer",
    "ExploringController",
    "CONTROLLERS",
    "CONTACT_MODELS",
    "make_controller",
]
