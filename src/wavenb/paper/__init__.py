"""The paper's example as its own layer: its parameters, its printed numbers, the one
reproduction report, the figure functions and the repository paths.

``from wavenb import paper`` gives the example; no library function defaults to these
numbers.  Names are loaded on first use, so that the command line, which reads only the
example's parameters, imports nothing else.
"""

from .. import io as _io
from .._lazy import attach
from .paths import figure_path as _figure_path

# The workbook's figures go to figures/ under the repository root: the paper layer says so,
# the plotting layer only asks wavenb.io.figure_directory().
_io.set_figure_directory(lambda: _figure_path(""))

_WHERE = {
    **{name: "example" for name in ("BEAM", "SUPPORT", "N_SPANS", "COMPENSATOR_EXPONENT",
                                    "FIT_BAND_HZ", "beam", "structural_zeros")},
    **{name: "paths" for name in ("data_path", "figure_path", "repo_root")},
    **{name: "datafiles" for name in ("DATA_FILES", "save_data")},
    **{name: "printed" for name in ("PAPER_VALUES", "paper_model", "printed_law")},
    **{name: "report" for name in ("VERDICTS", "COEFFICIENTS", "DROPPED", "DROPPED_REFERENCE",
                                   "ReproductionRow", "FirstFrequencyClaims", "half_unit",
                                   "verdict_for_number", "fixed_exponent_fit",
                                   "dropped_term_levels", "first_frequency_claims",
                                   "reproduction_report", "format_report", "markdown_report",
                                   "README_BLOCKS", "readme_blocks", "readme_with_blocks",
                                   "update_readme")},
}
_SUBMODULES = {"example", "paths", "printed", "report", "figures", "datafiles", "display",
               "explorer"}

__all__ = sorted(_WHERE) + ["display", "figures"]


__getattr__, __dir__ = attach(__name__, _WHERE, _SUBMODULES)
