"""Training runs: configs, the record store, checkpoints, kill-and-resume, learning."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import fisher_exact

from penaltyzoo.envs.aec import raw_env
from penaltyzoo.play.agent import build_agent
from penaltyzoo.play.match import Match
from penaltyzoo.play.records import RecordWriter, read_records, truncate_records
from penaltyzoo.train.config import load_config, parse_config
from penaltyzoo.train.run import TrainingRun

ROOT = Path(__file__).resolve().parents[1]

SMALL = {
    "name": "small",
    "env": {"preset": "hfo_code", "keeper_reward": "shaped", "keeper_observation": "kinematic"},
    "keeper": {"spec": "dqn", "args": {"hidden": [32, 32], "lr": 1e-3, "loss": "mse",
                                       "train_every": 1, "warmup_steps": 200,
                                       "reward_scale": 0.01}},
    "phases": [{"name": "a", "max_trials": 60, "promotion": {"rule": "never"},
                "kicker": {"spec": "spread", "args": {"angle_range": [-8, 8]}}},
               {"name": "b", "max_trials": 60, "promotion": {"rule": "never"},
                "kicker": {"spec": "spread", "args": {"angle_range": [-30, 30]}}}],
    "evaluation": {"trials": 40},
    "run": {"checkpoint_every": 25, "flush_every": 30},
}


# --------------------------------------------------------------------------- configs


TRAINING_CONFIGS = sorted(p for pattern in ("thesis-*.toml", "beyond-*.toml")
                          for p in (ROOT / "configs").glob(pattern))


@pytest.mark.parametrize("path", TRAINING_CONFIGS, ids=lambda p: p.name)
def test_every_committed_training_config_loads(path):
    cfg = load_config(path)
    assert cfg.phases


@pytest.mark.parametrize("change, key", [
    ({"bogus": 1}, "bogus"),
    ({"phases": [{"name": "a", "kicker": {"spec": "spread"}, "max_trials": -5}]},
     "phases.0.max_trials"),
    ({"phases": [{"name": "a", "kicker": {"spec": "spread"}, "promotion": {"k": "ten"}}]},
     "phases.0.promotion.k"),
    ({"phases": [{"name": "a", "kicker": {"spec": "spread"},
                  "promotion": {"counts": ["goalish"]}}]}, "phases.0.promotion.counts"),
    ({"env": {"presett": "hfo"}}, "presett"),
    ({"env": {"preset": "moon"}}, "moon"),
    ({"phases": []}, "phases"),
])
def test_bad_config_names_the_key(change, key):
    with pytest.raises(ValueError) as err:
        parse_config({**SMALL, **change})
    assert key in str(err.value)


def test_missing_and_malformed_config_files(tmp_path):
    with pytest.raises(FileNotFoundError, match="nope.toml"):
        load_config(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("name = [unclosed\n")
    with pytest.raises(ValueError, match="not valid TOML"):
        load_config(bad)


# --------------------------------------------------------------------------- record store


def _row(i):
    return {"trial": i, "outcome": "save" if i % 3 else "goal", "crossing_y": float(i),
            "side": "left", "run": "r", "phase": "p"}


def test_record_store_rolls_parts_and_survives_a_cut_journal(tmp_path):
    with RecordWriter(tmp_path, flush_every=4) as w:
        for i in range(10):
            w.append(_row(i))
    with open(tmp_path / "records" / "journal.jsonl", "a") as fh:
        fh.write('{"trial": 10, "outc')      # a kill in the middle of a line
    df = read_records(tmp_path)
    assert list(df["trial"]) == list(range(10))
    assert len(list((tmp_path / "records").glob("part-*"))) >= 2


def test_truncate_keeps_earlier_trials_only(tmp_path):
    with RecordWriter(tmp_path, flush_every=3) as w:
        for i in range(10):
            w.append(_row(i))
    assert truncate_records(tmp_path, 6) == 6
    assert list(read_records(tmp_path)["trial"]) == list(range(6))


# --------------------------------------------------------------------------- runs and resume


def _outcomes(run_dir):
    df = read_records(run_dir)
    return list(zip(df["trial"], df["phase"], df["outcome"], df["keeper_y"], strict=True))


def test_run_writes_folder_and_summary(tmp_path):
    cfg = parse_config(SMALL)
    summary = TrainingRun(cfg, tmp_path / "run", progress=False).run()
    assert summary["status"] == "passed"
    assert [p["trials"] for p in summary["phases"]] == [60, 60]
    assert summary["evaluation"]["trials"] == 40
    for name in ("config.toml", "state.json", "summary.json"):
        assert (tmp_path / "run" / name).is_file()
    df = read_records(tmp_path / "run")
    assert list(df["trial"]) == list(range(160))
    assert set(df["phase"]) == {"a", "b", "eval"}
    assert load_config(tmp_path / "run" / "config.toml").name == "small"


def test_interrupted_run_resumes_to_the_same_records(tmp_path):
    cfg = parse_config(SMALL)
    TrainingRun(cfg, tmp_path / "straight", progress=False).run()
    first = TrainingRun(cfg, tmp_path / "cut", progress=False, stop_after=77).run()
    assert first["status"] == "interrupted"
    assert len(read_records(tmp_path / "cut")) == 77
    TrainingRun(cfg, tmp_path / "cut", progress=False).run()
    assert _outcomes(tmp_path / "cut") == _outcomes(tmp_path / "straight")


def test_killed_run_resumes_with_no_duplicate_or_missing_trial(tmp_path):
    """SIGKILL mid-run (no chance to checkpoint), then `penaltyzoo train` again."""
    cfg_path = tmp_path / "small.toml"
    from penaltyzoo.train.config import dump_toml

    big = json.loads(json.dumps(SMALL))
    for p in big["phases"]:
        p["max_trials"] = 400
    cfg_path.write_text(dump_toml(big))
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "penaltyzoo.cli.main", "train", str(cfg_path), "--out", str(out),
           "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline:
        time.sleep(0.2)
        if (out / "state.json").exists() and (out / "records").exists():
            try:
                if len(read_records(out)) > 120:
                    break
            except Exception:   # a part being written: try again
                pass
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    killed_at = len(read_records(out))
    assert 0 < killed_at < 840, "the run must have been killed part way"
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    df = read_records(out)
    assert list(df["trial"]) == list(range(840))
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interruptions"] == 1


def test_resume_refuses_a_different_config(tmp_path):
    cfg = parse_config(SMALL)
    TrainingRun(cfg, tmp_path / "run", progress=False, stop_after=10).run()
    other = parse_config({**SMALL, "seed": 5})
    with pytest.raises(RuntimeError, match="different config"):
        TrainingRun(other, tmp_path / "run", progress=False).run()


def test_failed_phase_ends_the_run_honestly(tmp_path):
    cfg = parse_config({**SMALL, "keeper": {"spec": "still"},
                        "phases": [{"name": "hard", "max_trials": 50,
                                    "kicker": {"spec": "spread"}},
                                   {"name": "never", "max_trials": 50,
                                    "kicker": {"spec": "spread"}}]})
    summary = TrainingRun(cfg, tmp_path / "run", progress=False).run()
    assert summary["status"] == "failed"
    assert summary["failed_phase"] == "hard"
    assert [p["name"] for p in summary["phases"]] == ["hard"]
    assert summary["phases"][0]["trials"] == 50


# --------------------------------------------------------------------------- plug-in kicker

PLUGIN = textwrap.dedent('''
    import numpy as np
    from penaltyzoo import BaseAgent

    class LeftPostKicker(BaseAgent):
        """A user's kicker: always at the keeper's left, power 40."""
        name = "left-post"
        def act(self, observation, info):
            return np.array([25.0, 40.0], dtype=np.float32)
''')


@pytest.fixture
def plugin_dir(tmp_path, monkeypatch):
    (tmp_path / "my_kickers.py").write_text(PLUGIN)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(tmp_path), os.environ.get(
        "PYTHONPATH", "")]))
    yield tmp_path
    for name in ("my_kickers", "bad_kickers"):     # the next test's tmp folder is another
        sys.modules.pop(name, None)


def test_module_class_kicker_plays_through_eval_and_train(plugin_dir, capsys):
    from penaltyzoo.cli.main import main

    assert main(["eval", "--keeper", "still", "--kicker", "my_kickers:LeftPostKicker",
                 "--trials", "20", "--no-progress"]) == 0
    assert "left-post" in capsys.readouterr().out
    cfg = parse_config({**SMALL, "phases": [{"name": "plug", "max_trials": 20,
                                             "promotion": {"rule": "never"},
                                             "kicker": {"spec": "my_kickers:LeftPostKicker"}}],
                        "evaluation": {"trials": 5}})
    TrainingRun(cfg, plugin_dir / "run", progress=False).run()
    df = read_records(plugin_dir / "run")
    assert set(df["kicker"]) == {"left-post"}
    assert (df["side"] == "left").all()


def test_unknown_and_broken_plugins_get_clear_errors(plugin_dir):
    with pytest.raises(ValueError, match="registered kickers: .*spread"):
        build_agent("no-such-kicker", "kicker", raw_env())
    with pytest.raises(ValueError, match="cannot import module"):
        build_agent("no_such_module:Kicker", "kicker", raw_env())
    (plugin_dir / "bad_kickers.py").write_text("class NotAnAgent:\n    pass\n")
    with pytest.raises(TypeError, match="does not implement the agent protocol"):
        build_agent("bad_kickers:NotAnAgent", "kicker", raw_env())


def test_corrupt_checkpoint_is_refused_by_eval(tmp_path, capsys):
    from penaltyzoo.cli.main import main

    bad = tmp_path / "keeper.ckpt"
    bad.write_bytes(b"not a checkpoint at all")
    assert main(["eval", "--keeper", "dqn", "--checkpoint", str(bad), "--trials", "2",
                 "--no-progress"]) == 2
    assert "corrupt" in capsys.readouterr().err


# --------------------------------------------------------------------------- what is measured


def _save_rate(keeper_spec, trials, noise, **kwargs):
    env = raw_env(preset="hfo_code", noise=noise)
    keeper = build_agent(keeper_spec, "keeper", env, 1)
    kicker = build_agent("spread", "kicker", env, 2, angle_range=[-30, 30])
    match = Match(env, keeper, kicker)
    outcomes = [match.play(10_000 + t, learn=False)["outcome"] for t in range(trials)]
    return float(np.mean([o == "save" for o in outcomes]))


@pytest.mark.parametrize("noise", [True, False])
def test_oracle_saves_almost_everything_from_the_thesis_kicker(noise):
    assert _save_rate("oracle", 2000, noise) > 0.97


@pytest.mark.slow
def test_short_dqn_run_saves_significantly_more_than_random(tmp_path):
    cfg = parse_config({**SMALL, "phases": [{"name": "full", "max_trials": 400,
                                             "promotion": {"rule": "never"},
                                             "kicker": {"spec": "spread"}}],
                        "evaluation": {"trials": 300}})
    summary = TrainingRun(cfg, tmp_path / "run", progress=False).run()
    dqn_saves = round(summary["evaluation"]["save_rate"] * 300)
    env = raw_env(**cfg.env)
    match = Match(env, build_agent("random", "keeper", env, 3),
                  build_agent("spread", "kicker", env, 4))
    random_saves = sum(match.play(50_000 + t, learn=False)["outcome"] == "save"
                       for t in range(300))
    _, p = fisher_exact([[dqn_saves, 300 - dqn_saves], [random_saves, 300 - random_saves]],
                        alternative="greater")
    assert p < 1e-3, (dqn_saves, random_saves)


# --------------------------------------------------------------------------- experiments


def test_a_pool_of_runs_gives_what_serial_runs_give(tmp_path):
    """run_jobs in spawned worker processes: the same records and summaries as in-process."""
    from penaltyzoo.train.config import dump_toml
    from penaltyzoo.train.experiment import run_jobs

    path = tmp_path / "small.toml"
    path.write_text(dump_toml({**SMALL, "evaluation": {"trials": 10}}))
    summaries = {}
    for workers in (1, 2):
        jobs = [(str(path), seed, str(tmp_path / f"w{workers}" / f"seed{seed}"))
                for seed in (1, 2)]
        summaries[workers] = run_jobs(jobs, workers, max_trials=15, progress=False)
    for seed in (1, 2):
        a = read_records(tmp_path / "w1" / f"seed{seed}").drop(columns=["run"])
        b = read_records(tmp_path / "w2" / f"seed{seed}").drop(columns=["run"])
        assert a.equals(b) and len(a) == 40
    strip = ("run_dir", "wall_seconds", "provenance")
    assert [{k: v for k, v in s.items() if k not in strip} for s in summaries[1]] == [
        {k: v for k, v in s.items() if k not in strip} for s in summaries[2]]
