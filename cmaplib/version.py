"""The version of cmaplib (read by the build, by ``cmaplib.__version__`` and by the map files)."""

__version__ = "0.1.0"
