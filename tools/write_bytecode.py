"""Write the bytecode of what the project's processes import, once, after an install.

    python tools/write_bytecode.py     (with PYTHONDONTWRITEBYTECODE unset)

With ``PYTHONDONTWRITEBYTECODE`` set, every process (notebook kernels, sweep
workers, the tests' subprocesses) would otherwise compile again the sources
it imports: 1-2 s each, every time. Importing what those processes import
(cmaplib, the notebooks' kernel, papermill, the report, the tests) writes
the bytecode of exactly those modules; the packages of ``LAZY`` import more
later (numba its typing registries when a cached kernel loads, the kernel
its debugger) and are compiled whole. The rest of the environment
(JupyterLab's server, dask, the unused parts of scipy and pandas) is left
alone: compiling everything takes three times as long.
"""

import compileall
import importlib
import os
import pkgutil

import cmaplib

#: Imported by the processes at start.
IMPORTED = ("ipykernel.kernelapp", "matplotlib.pyplot", "nbclient", "nbconvert", "papermill", "pytest", "hypothesis")

#: Packages whose submodules are imported later, as they are used: compiled whole.
LAZY = ("numba", "llvmlite", "debugpy", "IPython", "ipykernel")

for module in pkgutil.walk_packages(cmaplib.__path__, "cmaplib."):
    if not module.name.endswith("__main__"):
        importlib.import_module(module.name)
for name in IMPORTED + LAZY:
    importlib.import_module(name)
for name in LAZY:
    compileall.compile_dir(os.path.dirname(importlib.import_module(name).__file__), quiet=2, workers=0)
