"""The docs site: ``mkdocs build --strict`` passes (a broken link, a page left out of the nav or
an API object that does not exist fails it), the command-line reference is what the parser
prints today, and the README is a landing page whose links all lead somewhere."""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"


def _cli_reference_module():
    spec = importlib.util.spec_from_file_location("make_cli_reference",
                                                  ROOT / "docs" / "make_cli_reference.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.skipif(importlib.util.find_spec("mkdocs") is None
                    or importlib.util.find_spec("mkdocstrings") is None,
                    reason="mkdocs or mkdocstrings is not installed: pip install -e '.[docs]'")
def test_the_site_builds_strict(tmp_path):
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir",
                           str(tmp_path / "site")], cwd=ROOT, capture_output=True, text=True,
                          timeout=600, env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})
    assert done.returncode == 0, done.stderr[-4000:]
    site = tmp_path / "site"
    for page in ("index.html", "cli/index.html", "api/index.html", "envs/penalty-v0/index.html",
                 "results/league/index.html", "architecture/index.html"):
        assert (site / page).is_file(), page
    api = (site / "api" / "index.html").read_text(encoding="utf-8")
    for name in ("penaltyzoo.envs.aec.raw_env", "penaltyzoo.play.agent.BaseAgent",
                 "penaltyzoo.play.match.Match", "penaltyzoo.play.loop.Trial",
                 "penaltyzoo.sim.batched.engine.BatchedSimulator"):
        assert f'id="{name}"' in api, name


def test_the_cli_reference_is_current():
    module = _cli_reference_module()
    page = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    assert page == module.render(), "docs/cli.md is stale: run python docs/make_cli_reference.py"


def test_the_cli_reference_has_every_command_with_its_help_and_examples():
    from penaltyzoo.cli.main import COMMANDS

    page = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    for name in COMMANDS:
        section = page.split(f"## `penaltyzoo {name}`\n", 1)[1].split("\n## ", 1)[0]
        assert f"usage: penaltyzoo {name}" in section, name
        assert "```bash\npenaltyzoo " in section, name     # its examples


def test_the_readme_is_a_landing_page_whose_links_resolve():
    text = README.read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 150
    links = re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", text)
    assert len(links) >= 10
    for link in links:
        if "://" not in link:
            assert (ROOT / link).exists(), link
    for command in ('pip install -e ".[render]" && penaltyzoo demo',
                    'pip install -e ".[test]" && python -m pytest'):
        assert command in text


def test_the_readmes_long_snippets_say_how_long_they_take():
    # prose, code, prose, code...: each long command's block is preceded by a paragraph that
    # gives its time on 2 cores
    chunks = README.read_text(encoding="utf-8").split("```")
    for command in ("penaltyzoo demo", "penaltyzoo train beyond-shaped", "python -m pytest"):
        at = next(i for i in range(1, len(chunks), 2) if command in chunks[i])
        paragraph = chunks[at - 1].strip().split("\n\n")[-1]
        assert re.search(r"\d+ (seconds|minutes?) on 2 cores", paragraph), command


def test_every_docs_page_is_in_the_nav():
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    for page in (ROOT / "docs").rglob("*.md"):
        assert page.relative_to(ROOT / "docs").as_posix() in nav, page


def _make_pages_module():
    spec = importlib.util.spec_from_file_location("make_pages", ROOT / "docs" / "make_pages.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_simple_rst_table_becomes_a_markdown_table():
    rst = ["=====  ==========", "index  action", "=====  ==========", "0      move left,",
           "       slightly", "1      stay | wait", "=====  =========="]
    assert _make_pages_module().simple_table(rst) == [
        "| index | action |", "|---|---|", "| 0 | move left, slightly |",
        "| 1 | stay \\| wait |"]


def test_the_env_pages_have_markdown_tables_not_preformatted_grids():
    for page in (ROOT / "docs" / "envs").glob("*.md"):
        text = page.read_text(encoding="utf-8")
        assert "=====" not in text, page.name
        assert "| agent | observation space | action space |" in text, page.name


def test_the_env_pages_are_what_the_generator_writes():
    # the pages come from the envs' docstrings, the options objects (EnvOptions,
    # ParallelOptions) and the Gymnasium views' signatures: a change there must regenerate them
    module = _make_pages_module()
    generated = module.pages(gifs=False)
    committed = {p.stem: p.read_text(encoding="utf-8")
                 for p in (ROOT / "docs" / "envs").glob("*.md")}
    assert set(committed) == set(generated), "docs/envs/ has pages the generator does not write"
    for name, text in generated.items():
        assert committed[name] == text, (f"docs/envs/{name}.md is stale: run "
                                         "python docs/make_pages.py --no-gifs")


def test_the_env_page_generator_follows_the_options_and_the_views(monkeypatch):
    module = _make_pages_module()
    monkeypatch.setattr(module, "MANUAL", module.MANUAL.replace("``max_cycles``", "``max_ticks``"))
    assert "`max_ticks`" in module.pages()["penalty-v0"]
    monkeypatch.delitem(module.VIEW_ARGUMENTS, "keeper_kwargs")
    with pytest.raises(KeyError, match="keeper_kwargs"):
        module.view_arguments()
