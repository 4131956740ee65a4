"""Renders docs/results.md and docs/stability.md from their templates in
scripts/results/ (results_template.md, stability_template.md): every line
`{{include NAME}}` is replaced by docs/results/NAME (a markdown table a study
wrote, or a summary that summaries.py computes from the saved CSVs, rebuilt
here first), so the documents always show the tables and numbers on disk.
Nothing is simulated: the pages regenerate whole from docs/results/.

    python3 scripts/results/make_docs.py"""
import pathlib
import re
import sys

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import summaries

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
    summaries.write_all()
    render("results_template.md", "results.md")
    render("stability_template.md", "stability.md")
