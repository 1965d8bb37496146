"""The rough edges a new user met: progress bars in logs, the league's bar and top lists,
aggregate intervals, the eval table, config errors and a missing run folder."""

from __future__ import annotations

import io
import math
import subprocess
import sys
from pathlib import Path

import pytest

from penaltyzoo.cli.common import outcome_text
from penaltyzoo.cli.main import main
from penaltyzoo.league.run import progress as league_progress
from penaltyzoo.league.run.config import load_league_config
from penaltyzoo.league.run.league_state import LeagueState
from penaltyzoo.league.run.metrics import summary_text
from penaltyzoo.league.run.ratings import Ratings
from penaltyzoo.train.config import load_config, parse_config
from penaltyzoo.train.experiment import aggregate
from penaltyzoo.train.progress import progress_bar, tick

ROOT = Path(__file__).resolve().parents[1]


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_no_bar_when_the_output_is_not_a_terminal():
    assert progress_bar(True, "evaluation", 10, stream=io.StringIO()) is None
    assert progress_bar(False, "evaluation", 10, stream=Terminal()) is None


def test_a_terminals_bar_is_redrawn_rarely_however_fast_the_trials():
    screen = Terminal()
    bar = progress_bar(True, "evaluation", 3000, stream=screen)
    for i in range(3000):
        tick(bar, [i % 2 == 0])
    bar.close()
    assert "3000/3000" in screen.getvalue()
    assert screen.getvalue().count("\r") < 30         # not one redraw a trial


def test_eval_into_a_log_writes_no_bar():
    done = subprocess.run([sys.executable, "-c", "import sys; from penaltyzoo.cli import main; "
                           "sys.exit(main())", "eval", "--keeper", "still", "--trials", "30"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "evaluation" not in done.stderr and "\r" not in done.stderr


def test_the_league_bar_counts_generations_as_its_text_does(monkeypatch):
    cfg = load_league_config(ROOT / "configs" / "league-small.toml")
    n = cfg.league.generations
    monkeypatch.setattr(sys, "stderr", Terminal())
    monkeypatch.setattr(league_progress, "live_metrics", lambda *a: {})
    monkeypatch.setattr(league_progress, "summary_text", lambda *a: "")
    bar = league_progress.league_bar(True, cfg, LeagueState())
    assert bar.total == n
    for g in range(1, n + 1):
        league_progress.show_progress(bar, LeagueState(generation=g), cfg, None)
    for stage in ("final", "done"):             # the closing evaluations: no generation more
        league_progress.show_progress(bar, LeagueState(stage, generation=n), cfg, None)
    assert bar.n == n
    bar.close()


def test_the_leagues_top_lists_show_the_ordinal_they_are_sorted_by():
    cfg = load_league_config(ROOT / "configs" / "league-small.toml")
    ratings = Ratings()
    ratings.players = {
        "steady": {"population": "keeper", "frozen": False, "mu": 26.0, "sigma": 1.0, "games": 9},
        "lucky": {"population": "keeper", "frozen": False, "mu": 30.0, "sigma": 3.0, "games": 2},
    }
    text = summary_text(LeagueState(generation=1, trial=10, ratings=ratings), cfg, {})
    line = next(x for x in text.splitlines() if "top keepers" in x)
    assert "ordinal" in line
    assert line.index("steady 23 (26") < line.index("lucky 21 (30")     # ratings as integers


def test_aggregate_intervals_stay_in_the_unit_interval():
    cfg = load_config(ROOT / "configs" / "beyond-shaped.toml")
    summaries = [{"seed": s, "status": "passed", "train_trials": 100, "wall_seconds": 1.0,
                  "phases": [{"name": "full", "passed": True, "failed": False,
                              "trials_to_criterion": 100}],
                  "evaluation": {"trials": 10, "save_rate": r, "non_goal_rate": r}}
                 for s, r in enumerate([1.0, 0.9, 1.0])]
    agg = aggregate(cfg, summaries)
    for key in ("accuracy_ci95", "non_goal_ci95"):
        low, high = agg[key]
        assert 0.0 <= low <= high <= 1.0
        assert high == 1.0                        # the t interval reached past 1
    one = aggregate(cfg, summaries[:1])
    assert all(math.isnan(v) for v in one["accuracy_ci95"])


def test_the_outcome_tables_shares_have_one_format():
    import pandas as pd

    table = pd.DataFrame({"outcome": ["goal", "save", "post"], "count": [1, 2, 0],
                          "shots": [3, 3, 3], "share": [1 / 3, 2 / 3, 0.0]})
    shares = [line.split()[-1] for line in outcome_text(table).splitlines()[1:]]
    assert shares == ["33.3%", "66.7%", "0.0%"]          # rates in %, one decimal


def test_a_misspelt_key_is_the_only_error(tmp_path):
    good = (ROOT / "configs" / "beyond-shaped.toml").read_text(encoding="utf-8")
    from penaltyzoo.core import toml

    data = toml.loads(good.replace("max_trials = 1500", "max_trial = 1500"))
    with pytest.raises(ValueError) as err:
        parse_config(data)
    assert "phases.0.max_trial: unknown key" in str(err.value)
    assert "at least 1 item" not in str(err.value)


def test_a_missing_run_folder_is_called_that(capsys):
    assert main(["eval", "--keeper", "runs/nonexistent", "--trials", "2", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "no such run folder: runs/nonexistent" in err
    assert "oracle" in err and "unknown keeper" not in err
