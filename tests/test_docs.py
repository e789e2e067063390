"""The documentation site: generated pages are complete, every page is in the navigation, the API
pages name modules that exist, the model cites papers (not private notes), and the tutorial's
commands run as written. The strict build itself runs in CI (``.ci/run``: ``mkdocs build --strict``)."""

from __future__ import annotations

import importlib
import re
import runpy
import shlex
from pathlib import Path

import pytest

from conftest import run_cli

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def test_command_reference_has_every_command():
    from gearmesh.cli import COMMANDS

    ns = runpy.run_path(str(DOCS / "gen_commands.py"), run_name="gen_commands")
    text = ns["commands_markdown"]()
    for name, module in COMMANDS.items():
        assert f"## `gearmesh {name}`" in text
        mod = importlib.import_module(f"gearmesh.cli.{module}")
        assert mod.EXAMPLE in text
    assert "--tip-relief CN,LN" in text and "--fourier N" in text and "--quiet" in text


def test_every_page_is_in_the_navigation_and_every_api_module_exists():
    config = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    pages = {p.relative_to(DOCS).as_posix() for p in DOCS.rglob("*.md")} | {"commands.md"}
    listed = set(re.findall(r"([\w/]+\.md)", config))
    assert pages == listed, f"not in nav: {pages - listed}; missing: {listed - pages}"
    for page in (DOCS / "api").glob("*.md"):
        for name in re.findall(r"^::: ([\w.]+)", page.read_text(encoding="utf-8"), flags=re.M):
            importlib.import_module(name)


def test_model_cites_papers_not_notes():
    text = (DOCS / "model.md").read_text(encoding="utf-8")
    assert "physics notes" not in text
    assert "Eq. (21)" in text or "Eq. 21" in text


def _tutorial_commands() -> list[str]:
    text = (DOCS / "tutorial.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```sh\n(.*?)```", text, flags=re.S)
    lines = [line for block in blocks for line in block.splitlines()]
    return [re.sub(r"\s+#.*$", "", line).strip() for line in lines if line.startswith("gearmesh ")]


FAST = [c for c in _tutorial_commands() if not c.startswith("gearmesh reproduce")]


def test_tutorial_has_the_commands_it_explains():
    cmds = _tutorial_commands()
    for command in (
        "presets",
        "info",
        "mesh",
        "example-config",
        "compare",
        "map",
        "sweep",
        "optimize",
        "reproduce",
    ):
        assert any(c.split()[1] == command for c in cmds), command


@pytest.mark.parametrize("command", FAST, ids=[" ".join(c.split()[1:3]) for c in FAST])
@pytest.mark.slow
def test_tutorial_commands_run_as_written(command, capsys, tmp_path, monkeypatch):
    """Each command in the order of the page, in one directory (example-config writes pair.toml)."""
    monkeypatch.chdir(tmp_path)
    argv = shlex.split(command)[1:]
    if ">" in argv:
        i = argv.index(">")
        argv, target = argv[:i], argv[i + 1]
    else:
        target = None
    if "pair.toml" in argv and target is None:
        code, out, _ = run_cli(["example-config"], capsys)
        (tmp_path / "pair.toml").write_text(out, encoding="utf-8")
    code, out, err = run_cli(argv, capsys)
    assert code == 0, err
    if target is not None:
        (tmp_path / target).write_text(out, encoding="utf-8")
    for word in argv:
        if word.endswith((".png", ".svg", ".csv", ".json")) and not word.startswith("-"):
            assert (tmp_path / word).stat().st_size > 0, word


@pytest.mark.slow
def test_tutorial_reproduce_runs_as_written(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (command,) = [c for c in _tutorial_commands() if c.startswith("gearmesh reproduce")]
    code, _, err = run_cli(shlex.split(command)[1:], capsys)
    assert code == 0, err


# --- the README's tour ---------------------------------------------------------------------------------

README = ROOT / "README.md"


def _readme_commands() -> list[str]:
    blocks = re.findall(r"```sh\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.S)[1:]  # after set-up
    lines = [line for block in blocks for line in block.splitlines()]
    return [re.sub(r"\s+#.*$", "", line).strip() for line in lines if line.startswith("gearmesh ")]


def _needs(command: str) -> str | None:
    """The extra a tour command needs, if any."""
    if "validate" in command and "--fe" in command:
        return "skfem"
    if command.startswith("gearmesh montecarlo") or "--robust" in command:
        return "distributed"
    return None


# the slow ones: every study of the paper, the timings, the big sweeps and studies of the extras
_SLOW = ("gearmesh reproduce", "gearmesh bench", "gearmesh validate", "gearmesh montecarlo", "--robust", "--speed-sweep")
TOUR = _readme_commands()


@pytest.mark.parametrize(
    "command",
    [pytest.param(c, marks=pytest.mark.slow) if any(s in c for s in _SLOW) else c for c in TOUR],
    ids=[" ".join(c.split()[1:3]) for c in TOUR],
)
def test_readme_tour_runs_as_written(command, capsys, tmp_path, monkeypatch):
    """Every command of the README's tour, as written, after the set-up commands."""
    need = _needs(command)
    if need is not None:
        pytest.importorskip(need, reason=f"the tour command needs an extra: {command}")
    monkeypatch.chdir(tmp_path)
    argv = shlex.split(command)[1:]
    target = None
    if ">" in argv:
        i = argv.index(">")
        argv, target = argv[:i], argv[i + 1]
    if "pair.toml" in argv and target is None:
        code, out, _ = run_cli(["example-config"], capsys)
        (tmp_path / "pair.toml").write_text(out, encoding="utf-8")
    code, out, err = run_cli(argv, capsys)
    assert code == 0, err
    if target is not None:
        (tmp_path / target).write_text(out, encoding="utf-8")
    for word in argv:
        if word.endswith((".png", ".svg", ".csv", ".json")) and not word.startswith("-"):
            assert (tmp_path / word).stat().st_size > 0, word


def test_readme_tour_covers_every_command():
    from gearmesh.cli import COMMANDS

    used = {c.split()[1] for c in TOUR}
    assert set(COMMANDS) <= used, set(COMMANDS) - used
