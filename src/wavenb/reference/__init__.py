"""The independent reference: the exact continuous Euler–Bernoulli beam (validation only).

Nothing in the model, the waves, the scattering relations, the chain or the control layer
imports this package, and it imports none of them: it shares with them only the conventions
of :mod:`wavenb.conventions`.  Everything here is closed form (wavenumbers, Krylov functions,
exact span transfer matrices and dynamic stiffnesses, the free-end scattering, multispan
natural frequencies by the Wittrick–Williams count).
"""

from .continuous import *  # noqa: F403
from .continuous import __all__  # noqa: F401
