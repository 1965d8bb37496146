"""What the installed package carries: the built-in players under its own namespace
(``penaltyzoo.agents``, found through the entry points), the shipped configs found by name, the
version from the distribution's metadata, and the old ``agents.`` specs still loading with a
warning.  (.ci/run checks the built wheel itself, from an empty folder of a fresh venv.)"""

from __future__ import annotations

import tomllib
import warnings
from importlib.metadata import entry_points, version
from pathlib import Path

import pytest

from penaltyzoo.cli.main import main
from penaltyzoo.core.shipped_configs import describe_shipped, find_config, shipped_configs
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.league.run.config import load_league_config
from penaltyzoo.play.agent import build_agent, resolve
from penaltyzoo.train.config import load_config

ROOT = Path(__file__).resolve().parents[1]
REPO_CONFIGS = {p.stem for p in (ROOT / "configs").glob("*.toml")}


@pytest.mark.parametrize("group", ["penaltyzoo.keepers", "penaltyzoo.kickers"])
def test_every_built_in_player_is_declared_under_the_package_and_loads(group):
    eps = list(entry_points(group=group))
    assert len(eps) >= 5
    for ep in eps:
        assert ep.value.startswith("penaltyzoo."), f"{ep.name} = {ep.value}"
        assert ep.load().__module__.startswith("penaltyzoo.")


def test_an_old_spec_loads_from_the_new_module_with_a_deprecation_warning():
    with pytest.warns(DeprecationWarning, match="penaltyzoo.agents.keepers:OracleKeeper"):
        cls = resolve("agents.keepers:OracleKeeper", "keeper")
    assert cls is resolve("oracle", "keeper")
    with pytest.warns(DeprecationWarning):
        assert resolve("agents.dqn:DQNKeeper", "keeper") is resolve("dqn", "keeper")


def test_the_new_spec_loads_without_a_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert resolve("penaltyzoo.agents.kickers:SpreadKicker", "kicker") is resolve(
            "spread", "kicker")


def test_an_old_name_that_is_no_module_of_ours_is_not_renamed():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="cannot import module 'agents.nothing'"):
            resolve("agents.nothing:Kicker", "kicker")


def _with_old_spec(tmp_path: Path, name: str, spec: str, old: str) -> Path:
    text = (ROOT / "configs" / f"{name}.toml").read_text(encoding="utf-8")
    assert f'spec = "{spec}"' in text
    path = tmp_path / f"old-{name}.toml"
    path.write_text(text.replace(f'spec = "{spec}"', f'spec = "{old}"', 1), encoding="utf-8")
    return path


def test_a_config_written_with_an_old_spec_still_loads(tmp_path):
    # a league config builds its members when it is loaded; a training config when it runs
    path = _with_old_spec(tmp_path, "league-small", "spread", "agents.kickers:SpreadKicker")
    with pytest.warns(DeprecationWarning, match="agents.kickers"):
        load_league_config(path)
    cfg = load_config(_with_old_spec(tmp_path, "beyond-shaped", "dqn", "agents.dqn:DQNKeeper"))
    with pytest.warns(DeprecationWarning, match="agents.dqn"):
        keeper = build_agent(cfg.keeper.spec, "keeper", raw_env(**cfg.env), **cfg.keeper.args)
    assert type(keeper).__module__ == "penaltyzoo.agents.dqn.keeper"


def test_every_repository_config_is_shipped_by_name():
    assert set(shipped_configs()) == REPO_CONFIGS
    assert load_config("beyond-shaped").name == "beyond-shaped"
    assert load_league_config("league-small").name == "league-small"
    assert find_config("beyond-shaped.toml") == shipped_configs()["beyond-shaped"]


def test_a_path_that_exists_wins_over_a_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "beyond-shaped").write_text("name = 'mine'\n", encoding="utf-8")
    assert find_config("beyond-shaped") == Path("beyond-shaped")


def test_a_name_that_is_neither_lists_the_shipped_names(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(FileNotFoundError, match="neither a file nor a shipped config") as err:
        find_config("beyond-shapd")
    assert all(name in str(err.value) for name in REPO_CONFIGS)
    with pytest.raises(FileNotFoundError, match="shipped config of that name is 'league-small'"):
        find_config("configs/league-small.toml")
    with pytest.raises(FileNotFoundError, match="does not exist$"):
        find_config("elsewhere/nothing.toml")


def test_the_cli_trains_a_name_and_refuses_an_unknown_one(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["train", "no-such-config"]) == 2
    err = capsys.readouterr().err
    assert "shipped configs: " in err and "beyond-shaped" in err
    assert not any(tmp_path.iterdir())


def test_penaltyzoo_configs_lists_each_with_its_description(capsys):
    assert main(["configs"]) == 0
    out = capsys.readouterr().out
    for path in (ROOT / "configs").glob("*.toml"):
        description = tomllib.loads(path.read_text(encoding="utf-8"))["description"]
        line = next(line for line in out.splitlines() if line.split()[:1] == [path.stem])
        assert line.endswith(description)
    commands = {c.name: c.command for c in describe_shipped()}
    assert commands["league-small"] == "league" and commands["beyond-shaped"] == "train"
    assert set(commands) == REPO_CONFIGS


def test_version_comes_from_the_installed_distribution(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"penaltyzoo {version('penaltyzoo')}"
