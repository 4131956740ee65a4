"""Renders docs/results.md and docs/stability.md from their templates in
scripts/results/ (results_template.md, stability_template.md): every line
`{{include NAME}}` is replaced by docs/results/NAME (a markdown table a study
wrote), so the documents always show the tables on disk.

    .venv/bin/python scripts/results/make_docs.py"""
import pathlib
import re

HERE = pathlib.Path(__file__).parent
ROOT = HERE.parents[1]
RES = ROOT / "docs" / "results"


def render(template, out):
    text = (HERE / template).read_text()

    def inc(m):
        p = RES / m.group(1)
        return p.read_text().rstrip() + "\n" if p.exists() else f"*(not yet computed: docs/results/{m.group(1)})*\n"

    text = re.sub(r"^\{\{include ([^}]+)\}\}\s*$", inc, text, flags=re.M)
    (ROOT / "docs" / out).write_text(text)


if __name__ == "__main__":
    render("results_template.md", "results.md")
    render("stability_template.md", "stability.md")
