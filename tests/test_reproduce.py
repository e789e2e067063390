"""The paper's reproduction (gearmesh.reproduce.chen_shao_2013): files, typed data, claims, report, browser."""

from __future__ import annotations

import csv
import importlib.util
import shutil
import sys
from dataclasses import replace

import pytest

from gearmesh.cli import main
from gearmesh.reproduce import Settings, evaluate_claims, reproduce_chen_shao_2013
from gearmesh.reproduce.chen_shao_2013 import CLAIMS, PaperData, claim, report
from gearmesh.reproduce.chen_shao_2013 import run as run_module

HAVE_MARKDOWN = importlib.util.find_spec("markdown_it") is not None
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# headless Chromium as root on a closed network (see the machine notes): no sandbox, no GPU, no
# background connections (each refused one would be logged)
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory):
    out = tmp_path_factory.mktemp("repro")
    return out, reproduce_chen_shao_2013(out, Settings.quick())


def verdicts(data: PaperData) -> dict[str, bool]:
    return {c.id: c.holds for c in evaluate_claims(data)}


def read_csv(path):
    with path.open(newline="") as f:
        return list(csv.reader(f))


def with_designs(fig, model, designs):
    """``fig`` (Fig. 3, 4 or 6) with the designs of one model's family replaced."""
    return replace(fig, families=tuple(replace(f, designs=designs) if f.model == model else f for f in fig))


# --- files ---------------------------------------------------------------------------------------


@pytest.mark.slow
def test_reproduction_writes_every_file(reproduction):
    out, r = reproduction
    expected = {f"fig{i}.{ext}" for i in (3, 4, 5, 6, 7, 9) for ext in ("png", "csv")} | {
        "report.md",
        "sensitivity.csv",
    }
    if HAVE_MARKDOWN:
        expected.add("report.html")
    assert expected == set(r.files)
    assert r.not_written == (() if HAVE_MARKDOWN else (("report.html", report.HTML_EXTRA),))
    for f in expected:
        assert (out / f).stat().st_size > 100
    md = (out / "report.md").read_text()
    for c in r.claims:
        assert c.id in md and c.verdict in md
    assert f"{r.held} of 16 claims hold" in md
    assert (out / "fig3.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "nan" not in (out / "fig5.csv").read_text().lower()
    variants = {row.variant for row in r.data.sensitivity.rows}
    assert variants >= {"as preset", "bore radius 10 mm", "E = 200 GPa"}
    assert len(repr(r)) < 120 and len(repr(r.data)) < 120 and len(repr(r.data.fig3)) < 200


def test_csv_rows_have_one_cell_per_column(reproduction):
    """Regression: fig3.csv, fig4.csv and fig6.csv had one more field per row than the header,
    so pandas read the model into the index and shifted every column."""
    out, r = reproduction
    for name in (f for f in r.files if f.endswith(".csv")):
        rows = read_csv(out / name)
        assert len(rows) > 1, name
        widths = {len(row) for row in rows[1:]}
        assert widths == {len(rows[0])}, (name, len(rows[0]), widths)
    for name in ("fig3.csv", "fig4.csv", "fig6.csv"):
        header, *rows = read_csv(out / name)
        assert header[-1] == "pair2_load_sharing"  # Model II has three pair slots, Model I two
        models = {row[0] for row in rows}
        assert models == {"I", "II"}
        assert all(row[-1] == "" for row in rows if row[0] == "I")
        assert all(row[-1] != "" for row in rows if row[0] == "II")
    if importlib.util.find_spec("pandas") is not None:
        import pandas as pd

        df = pd.read_csv(out / "fig3.csv")
        assert list(df.columns)[:2] == ["model", "delta_Ln"] and set(df["model"]) == {"I", "II"}


# --- claims: a registry of functions over typed data ---------------------------------------------


def test_claim_registry():
    ids = list(CLAIMS)
    assert len(ids) == 16 and ids[0] == "3.1-a" and ids[-1] == "3.3-b"
    assert ids == sorted(ids)  # the paper's order
    for spec in CLAIMS.values():
        assert (
            spec.section in ("3.1", "3.2", "3.3")
            and spec.figure.startswith("Fig")
            and spec.text
            and spec.test
        )
    with pytest.raises(ValueError, match="registered twice"):
        claim("3.1-a", figure="Fig. 3", text="again", test="again")
    with pytest.raises(ValueError, match="SECTION-LETTER"):
        claim("3.1", figure="Fig. 3", text="no letter", test="none")


def test_verdicts_follow_the_data(reproduction):
    """Deliberately contradicting typed data flip the verdicts: they are computed, not typed in."""
    _, r = reproduction
    d = r.data
    assert tuple(evaluate_claims(d)) == r.claims
    base = verdicts(d)

    fig6 = d.fig6  # reverse the load trend of the Harris map
    for fam in d.fig6:
        fr = [x.higher_fraction for x in fam.designs][::-1]
        fig6 = with_designs(
            fig6,
            fam.model,
            tuple(replace(x, higher_fraction=v) for x, v in zip(fam.designs, fr, strict=True)),
        )
    assert verdicts(replace(d, fig6=fig6))["3.2-a"] != base["3.2-a"]

    cases = d.fig9.cases  # the largest crack's corner contact
    flipped = replace(cases[-1], corner=not cases[-1].corner)
    assert verdicts(replace(d, fig9=replace(d.fig9, cases=(*cases[:-1], flipped))))["3.3-b"] != base["3.3-b"]

    fig4 = d.fig4  # corner contact exactly where the paper finds it, then nowhere
    for fam, cns in ((d.fig4["I"], (0.0, 0.3, 0.6)), (d.fig4["II"], (0.0, 0.3))):
        designs = tuple(
            replace(x, corner_approach=c in cns, corner_recess=False)
            for x, c in zip(fam.designs, fam.values, strict=True)
        )
        fig4 = with_designs(fig4, fam.model, designs)
    assert verdicts(replace(d, fig4=fig4))["3.1-h"] is True
    none = d.fig4
    for fam in d.fig4:
        none = with_designs(
            none,
            fam.model,
            tuple(replace(x, corner_approach=False, corner_recess=False) for x in fam.designs),
        )
    assert verdicts(replace(d, fig4=none))["3.1-h"] is False

    def best_at(fig, model, value):  # the smallest LSTE fluctuation of a family at one design
        fam = fig[model]
        return with_designs(
            fig,
            model,
            tuple(
                replace(x, lste_ptp=0.0) if v == value else x
                for x, v in zip(fam.designs, fam.values, strict=True)
            ),
        )

    paper = replace(d, fig3=best_at(best_at(d.fig3, "I", 1.4), "II", 0.8), fig4=best_at(d.fig4, "II", 1.5))
    assert verdicts(paper)["3.1-f"] is True
    assert verdicts(replace(d, fig3=best_at(d.fig3, "I", 0.2)))["3.1-f"] is False

    rising = (0.1, 0.2, 0.3, 0.4, 0.5)
    curves = tuple(replace(c, min_cn_at_design=rising) for c in d.fig7.curves)
    assert verdicts(replace(d, fig7=replace(d.fig7, curves=curves)))["3.2-e"] is True
    stuck = tuple(
        replace(c, min_cn_at_design=(0.1, 0.2, 0.3, float("inf"), float("inf"))) for c in d.fig7.curves
    )
    v = verdicts(replace(d, fig7=replace(d.fig7, curves=stuck)))
    assert v["3.2-e"] is False  # a limit not reached at two loads does not rise
    assert (
        "not reached"
        in {c.id: c for c in evaluate_claims(replace(d, fig7=replace(d.fig7, curves=stuck)))}["3.2-e"].numbers
    )


# --- report --------------------------------------------------------------------------------------


def test_report_without_markdown_library(reproduction, tmp_path, monkeypatch):
    """Without the 'report' extra the run writes report.md and says that report.html was not written."""
    _, r = reproduction
    monkeypatch.setitem(sys.modules, "markdown_it", None)  # import markdown_it raises ImportError
    inputs = report.ReportInputs(
        claims=r.claims, data=r.data, seconds=r.seconds, files=["fig3.png", "fig3.csv"], warnings=r.warnings
    )
    own, missing = run_module.write_report(tmp_path, inputs)
    assert own == ["report.md"] and missing == [("report.html", report.HTML_EXTRA)]
    assert not (tmp_path / "report.html").exists()
    md = (tmp_path / "report.md").read_text()
    assert "## Files not written" in md and f"- `report.html`: `{report.HTML_EXTRA}`" in md


@pytest.mark.slow
def test_cli_reproduce_says_what_was_not_written(reproduction, tmp_path, monkeypatch, capsys):
    _, r = reproduction
    monkeypatch.setattr(run_module, "compute", lambda settings, say: r.data)  # the fixture's numbers
    monkeypatch.setitem(sys.modules, "markdown_it", None)
    out = tmp_path / "rep"
    assert main(["reproduce", "chen-shao-2013", "--output", str(out), "--quick", "--quiet"]) == 0
    text, err = capsys.readouterr()
    assert (
        f"{r.held} of 16 claims hold" in text
        and "report.html not written" in err
        and "gearmesh[report]" in err
    )
    assert (out / "report.md").exists() and not (out / "report.html").exists()
    assert main(["reproduce", "chen-shao-2013", "--output", str(out / "report.md")]) == 2


def test_report_html_is_rendered_markdown(reproduction):
    pytest.importorskip("markdown_it", reason="report.html needs the 'report' extra (markdown-it-py)")
    out, r = reproduction
    page = (out / "report.html").read_text()
    assert page.startswith("<!DOCTYPE html>") and '<h2 id="claims">' in page
    claims_table = page.split('<h2 id="claims">', 1)[1].split("</table>", 1)[0]
    assert claims_table.count("<tr>") == len(r.claims) + 1  # header and one row per claim
    assert page.count('<strong class="holds">holds</strong>') == r.held
    assert page.count('<strong class="fails">does not hold</strong>') == len(r.claims) - r.held
    assert "**" not in page and "<code>gearmesh.reproduce.evaluate_claims</code>" in page
    assert page.count('<img src="data:image/png;base64,') == 6  # figures embedded, no other file needed


@pytest.mark.parametrize(
    "raw",
    [
        "a*b*c | d_e_f _g_ [h](i) [j][k] `l` <m> <http://n> &amp; \\o",
        "double zone [deg] 7.680; 0 < dLn <= 1; hf = root_radius / bore_radius is outside [1.4, 7.0]",
    ],
)
def test_markdown_text_is_literal(raw):
    """Text from the run (claims, warnings, variants) cannot turn into emphasis, links or table cells."""
    md_lib = pytest.importorskip("markdown_it", reason="needs the 'report' extra (markdown-it-py)")
    html = md_lib.MarkdownIt("commonmark").enable("table").render(f"| x |\n|---|\n| {report._md(raw)} |\n")
    cell = html.split("<td>", 1)[1].split("</td>", 1)[0]
    assert cell == raw.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


@pytest.mark.slow
def test_report_in_headless_chromium(reproduction, tmp_path):
    """report.html alone (copied away from its PNG files) loads in Chromium without console errors,
    every figure renders and the claims table has one row per claim, as computed."""
    pytest.importorskip("markdown_it", reason="report.html needs the 'report' extra (markdown-it-py)")
    sync_api = pytest.importorskip("playwright.sync_api", reason="needs playwright (pip install playwright)")
    if CHROMIUM is None:
        pytest.skip("no chromium on PATH (apt-get install chromium)")
    out, r = reproduction
    page_file = tmp_path / "report.html"
    shutil.copy(out / "report.html", page_file)
    problems: list[str] = []
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page()
            page.on(
                "console",
                lambda m: problems.append(f"console {m.type}: {m.text}") if m.type == "error" else None,
            )
            page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
            page.on("requestfailed", lambda q: problems.append(f"request failed: {q.url[:80]}"))
            page.goto(page_file.as_uri(), wait_until="load")
            page.wait_for_function("[...document.images].every(i => i.complete)", timeout=10_000)
            seen = page.evaluate(
                """() => {
                const imgs = [...document.images].map(i => [i.alt, i.naturalWidth, i.naturalHeight]);
                const table = document.getElementById('claims').nextElementSibling;
                const rows = table.tagName === 'TABLE'
                    ? [...table.tBodies[0].rows].map(r => [...r.cells].map(c => c.innerText.trim()))
                    : [];
                return {imgs, rows, text: document.body.innerText};
            }"""
            )
        finally:
            browser.close()
    assert problems == []
    figures = [f for f in r.files if f.endswith(".png")]
    assert [alt for alt, _, _ in seen["imgs"]] == figures
    assert all(w > 0 and h > 0 for _, w, h in seen["imgs"]), seen["imgs"]
    assert len(seen["rows"]) == len(r.claims)
    for row, c in zip(seen["rows"], r.claims, strict=True):
        assert row == [c.id, c.figure, c.text, c.test, c.numbers, c.verdict]
    assert "**" not in seen["text"] and "`" not in seen["text"]
