"""The README and docs/conventions.md: every number is generated from the data or checked.

- The README's marked blocks (the reproduction report, its summary, "beyond the paper") are
  regenerated from the committed data files (:func:`wavenb.paper.readme_blocks`) and must
  equal the text in the README, so a changed data value fails here until the README is
  regenerated.
- Outside those blocks the README carries no measured number: a scan finds every number in
  its prose (not in formulas set as code, equation and figure references, or list markers)
  and fails on any it does not know how to check. The "Performance" section onward is the
  benchmark's report and is excluded here.
- The numbers of docs/conventions.md (the example, the data grid, the command-line defaults)
  are compared with the package and the data files.
"""

from __future__ import annotations

import json
import re
import shutil

import pytest

from wavenb import cli, paper
from wavenb import io as wio
from wavenb.paper import data_path, repo_root

README = (repo_root() / "README.md").read_text(encoding="utf-8")
CONVENTIONS = (repo_root() / "docs" / "conventions.md").read_text(encoding="utf-8")


def _block(text: str, name: str) -> str:
    match = re.search(rf"<!-- {name}:start -->\n(.*?)<!-- {name}:end -->", text, flags=re.S)
    assert match, f"lacks the block {name!r}"
    return match.group(1)


def test_readme_quotes_the_reproduction_report() -> None:
    report = data_path("reproduction_report.md").read_text(encoding="utf-8")
    assert report.startswith("| item | paper | ours")
    assert _block(README, "reproduction-report") == report


@pytest.mark.parametrize("name", paper.README_BLOCKS)
def test_readme_blocks_are_generated_from_the_data(name: str) -> None:
    assert _block(README, name) == paper.readme_blocks()[name], (
        f"README block {name!r} is stale: run "
        "python -c 'from wavenb.paper import update_readme; update_readme()'")


def _copy_data(tmp_path):
    for name in ("reproduction_report.md", "reproduction_report.json", "model.json",
                 "stability_summary.json", "fig5_scattering.csv", "design_space.json"):
        shutil.copy(data_path(name), tmp_path / name)
    return tmp_path


@pytest.mark.parametrize(("file", "change", "block"), [
    ("stability_summary.json", lambda d: d.update(nyquist_count=2), "beyond-the-paper"),
    ("stability_summary.json", lambda d: d.update(statespace_states=58), "beyond-the-paper"),
    ("model.json", lambda d: d["controller"].update(gain=-2400.0), "reproduction-summary"),
    ("model.json", lambda d: d["fit"]["band_hz"].__setitem__(1, 700.0), "beyond-the-paper"),
    ("reproduction_report.json", lambda d: d["rows"][2].update(verdict="differs"),
     "reproduction-summary"),
])
def test_a_changed_data_value_changes_the_readme(tmp_path, file, change, block) -> None:
    folder = _copy_data(tmp_path)
    data = json.loads((folder / file).read_text(encoding="utf-8"))
    change(data)
    (folder / file).write_text(json.dumps(data), encoding="utf-8")
    assert paper.readme_blocks(folder)[block] != _block(README, block)


def test_a_changed_data_file_value_changes_the_summary(tmp_path) -> None:
    folder = _copy_data(tmp_path)
    cols = wio.read_csv(folder / "fig5_scattering.csv")
    cols["G_re"][0] *= 1.001
    wio.write_csv(folder / "fig5_scattering.csv", cols)
    assert paper.readme_blocks(folder)["reproduction-summary"] != _block(
        README, "reproduction-summary")


_EXEMPT = [
    r"```.*?```",                                     # fenced code: checked below
    r"`[^`]*`",                                        # formulas and identifiers set as code
    r"<!-- ([\w-]+):start -->.*?<!-- \1:end -->",     # generated blocks
    r"\beqs?\. ?\(?[\d–, ()]+\)?",                    # equation references
    r"\(\d+\)(–\(\d+\))?|\(A\d\)",
    r"§\d", r"Figures? \d(–\d)?", r"Fig\. \d",
    r"\bnotebooks? \d\d[ab]?(( and |, |–)\d\d[ab]?)*",
    r"^\d+\. ",                                       # ordered-list markers
]
#: Numbers allowed in README prose, each with the check that ties it to the package.
_CHECKED = {"1 kHz": lambda: paper.dropped_term_levels.__defaults__ == (1e3,)}


def test_readme_prose_has_no_unchecked_number() -> None:
    text = README[:README.index("## Performance")]
    for pattern in _EXEMPT:
        text = re.sub(pattern, " ", text, flags=re.S | re.M)
    for phrase, check in _CHECKED.items():
        assert check(), phrase
        text = text.replace(phrase, " ")
    left = [text[max(0, m.start() - 30):m.end() + 10] for m in
            re.finditer(r"(?<![\w.])\d+(\.\d+)?(e[-+]?\d+)?", text)]
    assert not left, f"numbers in README prose that no test checks: {left}"


def test_readme_command_line_example_uses_the_papers_example() -> None:
    code = re.findall(r"```sh\n(.*?)```", README, flags=re.S)
    line = next(c for block in code for c in block.splitlines() if "--spans" in c)
    spans = int(re.search(r"--spans (\d+)", line).group(1))
    gain = float(re.search(r"--gain (-?[\d.e+]+)", line).group(1))
    assert spans == paper.N_SPANS
    assert gain == paper.printed_law("P").coefficient


def _table(text: str, name: str) -> dict[str, str]:
    rows = [r for r in _block(text, name).splitlines() if r.startswith("|")][2:]
    return {r.split("|")[1].strip(): r.split("|")[2:-1] for r in rows}


def _number(cell: str) -> float:
    return float(re.match(r"\s*([-+]?[\d.]+(e[-+]?\d+)?)", cell).group(1))


def test_conventions_example_matches_the_package() -> None:
    t = {k: _number(v[0]) for k, v in _table(CONVENTIONS, "example-table").items()}
    b, sp = paper.BEAM, paper.SUPPORT
    assert t["spans, one element each"] == paper.N_SPANS
    assert t["span length"] == b.length
    assert t["bending stiffness `EI`"] == b.EI
    assert t["mass per length `ρA`"] == b.rhoA
    assert t["loss factor `ε`"] == b.eps
    assert t["deflection spring `k1`"] == sp.k1
    assert t["rotational spring `k2`"] == sp.k2


def test_conventions_grid_matches_the_data_files() -> None:
    t = {k: _number(v[0]) for k, v in _table(CONVENTIONS, "grid-table").items()}
    for name in ("fig4_eigenvalues.csv", "fig5_scattering.csv", "fig6_frf.csv"):
        f = wio.read_csv(data_path(name))["freq_hz"]
        assert f[0] == t["`fmin`"] and f[-1] == t["`fmax`"], name
        assert f.size >= t["`rows`"], name


def test_conventions_command_line_defaults_match_the_parser() -> None:
    t = _table(CONVENTIONS, "cli-table")
    frf = next(a for a in cli.build_parser()._subparsers._group_actions[0].choices.values()
               if any(o.dest == "spans" for o in a._actions))
    default = {a.dest: a.default for a in frf._actions}
    assert _number(t["`--spans N`"][1]) == default["spans"]
    lo, hi = (float(x) for x in t["`--fmin`, `--fmax`"][1].split(","))
    assert (lo, hi) == (default["fmin"], default["fmax"])
    assert _number(t["`--points`"][1]) == default["points"]
    assert default["gain"] is None


def test_docs_cite_nothing_outside_the_repository() -> None:
    for text in (README, CONVENTIONS):
        assert "/work/" not in text and "../shared" not in text and "CONVENTIONS.md" not in text


def _section(text: str, heading: str) -> str:
    start = text.index(f"## {heading}\n")
    end = text.find("\n## ", start + 1)
    return text[start:end if end >= 0 else None]


def test_the_two_commands_section_is_short_and_points_to_the_details() -> None:
    section = _section(README, "Two commands")
    lines = [ln for ln in section.splitlines() if ln.strip()]
    assert len(lines) <= 16, f"'Two commands' has {len(lines)} lines: move details to docs/"
    assert "docs/workbook.md" in section
    assert (repo_root() / "docs" / "workbook.md").is_file()


def test_no_doc_mentions_the_removed_fork_server() -> None:
    docs = {"README.md": README, **{f"docs/{p.name}": p.read_text(encoding="utf-8")
                                    for p in (repo_root() / "docs").glob("*.md")}}
    for name, text in docs.items():
        found = re.findall(r"(?i)forked|fork server|forked_kernels|fast_imports|"
                           r"WAVENB_KERNEL_SERVER|TEST_TX", text)
        assert not found, f"{name} still mentions {sorted(set(found))}"


def test_readme_names_the_pinned_mathjax_package() -> None:
    makefile = (repo_root() / "Makefile").read_text(encoding="utf-8")
    version = re.search(r"^MATHJAX_VERSION\s*:=\s*(\S+)$", makefile, flags=re.M).group(1)
    assert f"`mathjax@{version}`" in README


def test_readme_command_line_examples_write_to_git_ignored_paths() -> None:
    import subprocess

    code = "\n".join(re.findall(r"```sh\n(.*?)```", README, flags=re.S))
    outs = re.findall(r"--out (\S+)", code)
    assert outs, "the README's command-line examples write no file"
    for out in outs:
        ignored = subprocess.run(["git", "check-ignore", "-q", out], cwd=repo_root())
        assert ignored.returncode == 0, f"the README's example writes {out}, which git tracks"
