"""wavenb — travelling waves of finite-element cells, their scattering, and wave-based
control, reproducing *A wave-based controller design for general flexible structures*.

``import wavenb as wn`` gives the pipeline's verbs and value types (``wn.FECell``,
``wn.element_waves``, ``wn.fractional_compensator``, ``wn.nyquist_count``, …; at most 80
names with the subpackages), loaded on first use so that ``import wavenb`` itself costs almost
nothing; every other public name stays in its subpackage (``wn.waves.stop_bands``).
``from wavenb import paper`` gives the paper's example.  The subpackages follow the paper's
chain:

- :mod:`wavenb.model` — parameters, the element from generated code, assembly, condensed
  cells (eqs. 1–4, 28–30);
- :mod:`wavenb.waves` — wave split, real-Jordan form, transitional relation (eqs. 5–15);
- :mod:`wavenb.scattering` — boundaries, supports, two-ports (eqs. 16–22, 32–36);
- :mod:`wavenb.structures` — the wave-model chain and the independent global FE;
- :mod:`wavenb.control` — power-law models, eq. (26), the analytic design (eqs. 23–27,
  37–39), rational approximations, state space, synthesis;
- :mod:`wavenb.analysis` — frequency-response analysis, the state-space beam, stability,
  studies;

and beside them :mod:`wavenb.reference` (the exact continuous beam, for validation only),
:mod:`wavenb.paper` (the example), :mod:`wavenb.symbolic` (the sympy derivation and the code
generator), :mod:`wavenb.conventions`, :mod:`wavenb.io`, :mod:`wavenb.plotting` and
:mod:`wavenb.cli`.

The conventions (state ordering ``[y, θ, V, M]``, signs, wave order and scaling) are stated
in the README and in :mod:`wavenb.conventions`.

Examples
--------
>>> import numpy as np
>>> import wavenb as wn
>>> from wavenb import paper
>>> omega = 2 * np.pi * np.array([10.0, 100.0])
>>> h_wave = paper.beam().receptance(omega)
>>> h_fe = wn.fe_receptance(paper.beam(), omega)
>>> bool(np.allclose(h_wave, h_fe, rtol=1e-9, atol=0))
True
"""

from ._lazy import attach as _attach
from ._names import NAMES as _NAMES

__version__ = "0.1.0"

_SUBPACKAGES = ("conventions", "model", "waves", "scattering", "structures", "control",
                "analysis")
_MODULES = {"paper", "reference", "symbolic", "io", "plotting", "cli", *_SUBPACKAGES}

# The curated names (``_names.NAMES``, a part of the pipeline subpackages' ``__all__``) are
# resolved on first access.
__getattr__, __dir__ = _attach(__name__, _NAMES, _MODULES)

__all__ = ["__version__"]
