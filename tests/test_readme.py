"""The README quotes the computed reproduction report verbatim."""

import re

from wavenb.paper import data_path, repo_root


def test_readme_quotes_the_reproduction_report() -> None:
    readme = (repo_root() / "README.md").read_text(encoding="utf-8")
    match = re.search(r"<!-- reproduction-report:start -->\n(.*?)<!-- reproduction-report:end -->",
                      readme, flags=re.S)
    assert match, "README lacks the reproduction-report block"
    report = data_path("reproduction_report.md").read_text(encoding="utf-8")
    assert report.startswith("| item | paper | ours |")
    assert match.group(1) == report
