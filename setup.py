"""The build's one computed setting (the rest is pyproject.toml): the named worlds ship inside the wheel.

``environments/`` (the worlds the paper uses, as data files) is installed as
the package data ``cmaplib/environments/``, so that ``cmap identify aaai1994``
works from any folder once the wheel is installed (``cmaplib.sim.world``
looks there first, then beside a checkout).
"""

from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["cmaplib", "cmaplib.*"]) + ["cmaplib.environments"],
    package_dir={"cmaplib.environments": "environments"},
    package_data={"cmaplib.environments": ["*.geojson", "README.md"]},
    exclude_package_data={"cmaplib.environments": ["*.py"]},
)
