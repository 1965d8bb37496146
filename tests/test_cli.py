"""The command line: a table of commands, each module imported only when its command runs."""

from __future__ import annotations

import importlib
import json
import subprocess
import sys

import pytest

from penaltyzoo.cli.main import COMMANDS, build_parser


def _imported_after(code: str) -> set[str]:
    """The modules a fresh interpreter holds after running ``code``."""
    probe = f"import sys, json\n{code}\nprint(json.dumps(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True).stdout
    return set(json.loads(out.splitlines()[-1]))


def test_help_loads_no_command():
    mods = _imported_after("from penaltyzoo.cli.main import build_parser; build_parser()")
    assert not {m for m in mods if m.startswith(("penaltyzoo.cli.commands.", "penaltyzoo.train",
                                                 "penaltyzoo.league", "penaltyzoo.studies"))}
    assert not {"torch", "scipy", "pydantic"} & mods


def test_a_command_loads_only_what_it_needs():
    mods = _imported_after("from penaltyzoo.cli.main import build_parser; build_parser('eval')")
    assert "penaltyzoo.cli.commands.eval" in mods
    assert not {m for m in mods if m.startswith(("penaltyzoo.league", "penaltyzoo.studies",
                                                 "penaltyzoo.cli.commands.train"))}
    assert "torch" not in mods


@pytest.mark.parametrize("name", list(COMMANDS))
def test_every_command_module_declares_its_options_and_runs(name):
    module = importlib.import_module(COMMANDS[name][0])
    assert callable(module.add_arguments) and callable(module.run)
    parser = build_parser(name)
    sub = next(a for a in parser._actions if a.dest == "command")
    assert sub.choices[name].get_default("func") is module.run


def test_unknown_command_and_bad_numbers_are_refused(capsys):
    from penaltyzoo.cli.main import main

    with pytest.raises(SystemExit):
        main(["referee"])
    assert "invalid choice" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["eval", "--trials", "-1"])
    assert "--trials must be positive" in capsys.readouterr().err
