"""Every study takes its config folder and its output folder as arguments, and the command line
gives it the clone's configs/ and results/ by default, whatever the working directory."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from penaltyzoo.cli import main
from penaltyzoo.cli.commands import reproduce as reproduce_command
from penaltyzoo.cli.main import build_parser
from penaltyzoo.studies.future_work.comparisons import comparisons
from penaltyzoo.studies.future_work.study import reproduce_future
from penaltyzoo.studies.side_bias import study_configs
from penaltyzoo.studies.thesis.plan import study_plan

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def elsewhere(tmp_path, monkeypatch) -> Path:
    """A working directory outside the clone."""
    cwd = tmp_path / "elsewhere"
    cwd.mkdir()
    monkeypatch.chdir(cwd)
    return cwd


@pytest.mark.parametrize("argv", [["reproduce", "thesis"], ["league-study", "league"]])
def test_the_defaults_are_the_clones_folders_from_any_working_directory(elsewhere, argv,
                                                                        capsys):
    args = build_parser(argv[0]).parse_args(argv)
    assert (args.configs, args.results) == (ROOT / "configs", ROOT / "results")
    with pytest.raises(SystemExit):
        main([argv[0], "--help"])
    help_text = capsys.readouterr().out
    assert "--configs DIR" in help_text and "--results DIR" in help_text
    assert "the clone's configs/" in " ".join(help_text.split())


@pytest.mark.parametrize("what, name", [("thesis", "reproduce"), ("side-bias", "run_study"),
                                        ("future-work", "reproduce_future")])
def test_reproduce_hands_its_folders_to_the_study(elsewhere, monkeypatch, what, name):
    seen = {}

    def study(seeds, runs, out, configs_dir, **kw):
        seen.update(seeds=seeds, runs=runs, out=out, configs=configs_dir)
        return out / "report.md"

    monkeypatch.setattr(reproduce_command, name, study)
    assert main(["reproduce", what, "--seeds", "2", "--no-progress"]) == 0
    assert seen == {"seeds": [1, 2], "runs": Path("runs") / what, "out": ROOT / "results",
                    "configs": ROOT / "configs"}
    assert main(["reproduce", what, "--configs", "c", "--results", "r", "--no-progress"]) == 0
    assert (seen["configs"], seen["out"], len(seen["seeds"])) == (Path("c"), Path("r"), 10)


def test_the_plans_read_a_config_folder_of_their_own_from_elsewhere(tmp_path, elsewhere):
    configs = tmp_path / "my-configs"
    shutil.copytree(ROOT / "configs", configs)
    plan = study_plan(configs, tmp_path / "derived", ablations=True)
    assert all(p.parent in (configs, tmp_path / "derived") for p in plan.configs.values())
    assert all(p.is_file() for p in plan.configs.values())
    side = study_configs(configs, tmp_path / "side")
    assert side["beyond"] == configs / "beyond-sparse-curriculum.toml"
    assert not list(elsewhere.iterdir())                     # nothing written where it ran


def test_a_config_folder_without_a_studys_config_is_refused_by_name(tmp_path, elsewhere):
    (tmp_path / "empty").mkdir()
    needed = comparisons(["dqfd"])[0].configs[0]
    with pytest.raises(FileNotFoundError, match=f"needs config .*{needed}.toml"):
        reproduce_future([1], tmp_path / "runs", tmp_path / "out", tmp_path / "empty",
                         only=["dqfd"], progress=False)
