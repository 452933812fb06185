"""Shared test configuration: headless matplotlib, reproducible hypothesis runs."""

import matplotlib
from hypothesis import settings

# Headless plotting in the test processes themselves.  Not through MPLBACKEND: an environment
# variable would reach the Jupyter kernels nbval starts in the same run, and a kernel on Agg
# shows no inline figures, so its outputs would differ from the stored ones.
matplotlib.use("Agg")

# No example database (nothing written into the tree) and a fixed seed, so CI is repeatable.
settings.register_profile("wavenb", database=None, derandomize=True, deadline=None)
settings.load_profile("wavenb")
