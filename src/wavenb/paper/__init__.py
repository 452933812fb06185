"""The paper's example as its own layer: its parameters, its printed numbers, the one
reproduction report, the figure functions and the repository paths.

``from wavenb import paper`` gives the example; no library function defaults to these
numbers.  Names are loaded on first use, so that the command line, which reads only the
example's parameters, imports nothing else.
"""

from .._lazy import attach

_WHERE = {
    **{name: "example" for name in ("BEAM", "SUPPORT", "N_SPANS", "COMPENSATOR_EXPONENT",
                                    "FIT_BAND_HZ", "beam", "structural_zeros")},
    **{name: "paths" for name in ("data_path", "figure_path", "repo_root")},
    **{name: "printed" for name in ("PAPER_VALUES", "paper_model")},
    **{name: "report" for name in ("ReportRow", "ReproductionRow", "format_report",
                                   "format_reproduction_table", "markdown_report",
                                   "reproduction_report", "reproduction_table")},
}
_SUBMODULES = {"example", "paths", "printed", "report", "figures", "datafiles", "display",
               "explorer"}

__all__ = sorted(_WHERE) + ["display", "figures"]


__getattr__, __dir__ = attach(__name__, _WHERE, _SUBMODULES)
