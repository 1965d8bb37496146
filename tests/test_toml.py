"""core/toml.py: the one place TOML is read and written."""

from __future__ import annotations

import pytest

from penaltyzoo.core.toml import TOMLDecodeError, dump_toml, loads, read_toml


def test_the_writer_round_trips_a_resolved_config():
    data = {"name": "x", "seed": 3, "rate": 0.5, "flag": True, "list": [1, 2],
            "env": {"preset": "hfo", "nested": {"a": "b\"c"}},
            "phases": [{"name": "a", "kicker": {"spec": "spread", "args": {"k": [1, 2]}}},
                       {"name": "b", "skip": None}]}
    back = loads(dump_toml(data))
    data["phases"][1].pop("skip")          # TOML has no null: None keys are left out
    assert back == data


def test_reading_names_the_file_and_what_it_should_be(tmp_path):
    with pytest.raises(FileNotFoundError, match="league config file .*nope.toml does not exist"):
        read_toml(tmp_path / "nope.toml", "league config")
    bad = tmp_path / "bad.toml"
    bad.write_text("a = [1,\n")
    with pytest.raises(ValueError, match="config .*bad.toml is not valid TOML"):
        read_toml(bad)
    with pytest.raises(TOMLDecodeError):
        loads("= 1")


def test_the_command_line_reads_toml_literals():
    from penaltyzoo.cli.players import literal as _literal

    assert _literal("[-30, 30]") == [-30, 30]
    assert _literal("{a = 1}") == {"a": 1}
    assert _literal("'spl'") == "spl"
    assert _literal("spl") == "spl"
