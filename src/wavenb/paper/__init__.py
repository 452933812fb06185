"""The paper's example as its own layer: its parameters, its printed numbers, the one
reproduction report, the figure functions and the repository paths.

``from wavenb import paper`` gives the example; no library function defaults to these
numbers.  Names are loaded on first use, so that the command line, which reads only the
example's parameters, imports nothing else.
"""

from importlib import import_module

_WHERE = {
    **{name: "example" for name in ("BEAM", "SUPPORT", "N_SPANS", "COMPENSATOR_EXPONENT",
                                    "FIT_BAND_HZ", "beam", "structural_zeros")},
    **{name: "paths" for name in ("data_path", "figure_path", "repo_root")},
    **{name: "printed" for name in ("PAPER_VALUES", "paper_model")},
    **{name: "report" for name in ("ReportRow", "ReproductionRow", "format_report",
                                   "format_reproduction_table", "markdown_report",
                                   "reproduction_report", "reproduction_table")},
}
_SUBMODULES = {"example", "paths", "printed", "report", "figures", "display"}

__all__ = sorted(_WHERE) + ["display", "figures"]


def __getattr__(name: str):
    if name in _WHERE:
        value = getattr(import_module(f"{__name__}.{_WHERE[name]}"), name)
        globals()[name] = value
        return value
    if name in _SUBMODULES:
        return import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
