"""Shared test configuration: headless matplotlib, reproducible hypothesis runs."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")

from hypothesis import settings  # noqa: E402

# No example database (nothing written into the tree) and a fixed seed, so CI is repeatable.
settings.register_profile("wavenb", database=None, derandomize=True, deadline=None)
settings.load_profile("wavenb")
