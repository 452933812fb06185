"""Shared test configuration: bytecode caches, headless matplotlib, reproducible hypothesis
runs."""

import os
import sys

# Bytecode caches are allowed even where the environment forbids them, as the Makefile does
# (``unexport PYTHONDONTWRITEBYTECODE``), so that ``pytest`` run directly costs what ``make
# test`` costs: without them every xdist worker and every command-line subprocess of a test
# compiles the package and the tests from source again.  Set before the workers start and
# before the test modules are imported; __pycache__ is git-ignored.
os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
sys.dont_write_bytecode = False

import matplotlib  # noqa: E402
from hypothesis import settings  # noqa: E402

# Headless plotting in the test processes themselves.  Not through MPLBACKEND: an environment
# variable would reach the Jupyter kernels nbval starts in the same run, and a kernel on Agg
# shows no inline figures, so its outputs would differ from the stored ones.
matplotlib.use("Agg")

# No example database (nothing written into the tree) and a fixed seed, so CI is repeatable.
settings.register_profile("wavenb", database=None, derandomize=True, deadline=None)
settings.load_profile("wavenb")
