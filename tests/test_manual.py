"""The env's docstring is its manual (envs/manual.py): its options table is the options
objects' fields (every argument with its default, allowed values and description), and its index
tables agree with the env's own spaces and action tables."""

from __future__ import annotations

import dataclasses
import inspect
import re
from pathlib import Path

import penaltyzoo
from penaltyzoo import KEEPER, KICKER
from penaltyzoo.envs.actions import keeper_action_set
from penaltyzoo.envs.manual import MANUAL
from penaltyzoo.envs.options import EnvOptions, ParallelOptions
from penaltyzoo.envs.parallel import PenaltyParallelEnv

PAGE = Path(__file__).resolve().parents[1] / "docs" / "envs" / "penalty-v0.md"


def test_the_envs_docstring_is_the_manual():
    assert penaltyzoo.raw_env.__doc__ == MANUAL == PenaltyParallelEnv.__doc__
    for maker in (penaltyzoo.env, penaltyzoo.parallel_env):     # help(penaltyzoo.env) too
        assert maker.__doc__.endswith(MANUAL) and maker.__doc__ != MANUAL
    for section in ("Observation space", "Action space", "Rewards", "Starting state",
                    "Episode end", "Arguments", "Version history"):
        assert f"\n{section}\n" in MANUAL, section


def _row(name: str) -> str | None:
    """The manual's options-table row of ``name``, or None."""
    rows = [line for line in MANUAL.splitlines() if line.startswith(f"| ``{name}`` |")]
    return rows[0] if len(rows) == 1 else None


def test_every_argument_is_an_option_with_a_description_in_the_manuals_table():
    own = {penaltyzoo.raw_env: (EnvOptions,), PenaltyParallelEnv: (ParallelOptions, EnvOptions)}
    for cls, option_classes in own.items():
        params = [p for name, p in inspect.signature(cls.__init__).parameters.items()
                  if name != "self"]
        fields = {f.name: f for c in option_classes for f in dataclasses.fields(c)}
        assert len(params) >= 22 and [p.name for p in params] == list(fields), cls
        for p in params:
            f = fields[p.name]
            assert p.default == f.default, p.name
            assert f.metadata["description"].strip() and f.metadata["allowed"].strip(), p.name
            row = _row(p.name)
            assert row is not None, f"{p.name} has no row in the manual's options table"
            cells = [c.strip() for c in row.strip("|").split("|")]
            assert len(cells) == 5, row          # option, type, default, allowed, what it sets
            assert cells[2] == f"``{f.default!r}``", row
            assert cells[3] == f.metadata["allowed"] and cells[4] == f.metadata["description"]


def test_the_options_table_is_markdown_not_a_preformatted_grid():
    table = MANUAL[MANUAL.index("\nArguments\n"):MANUAL.index("\nVersion history\n")]
    assert "| option | type | default | allowed | what it sets |\n|---|---|---|---|---|" in table
    assert "====" not in table
    # the docs page (docs/make_pages.py) carries the same rows as a Markdown table
    page = PAGE.read_text(encoding="utf-8")
    body = page[page.index("## Arguments"):page.index("## Version history")]
    assert "```" not in body
    for row in table.splitlines():
        if row.startswith("| ``"):
            assert row.replace("``", "`") in body, row


def test_the_index_tables_are_the_envs():
    rows = re.findall(r"^(\d)\s+move (left|right), [a-z ]+?\s+([\d.]+)\s+([+-]\d+)$", MANUAL,
                      flags=re.M)
    table = keeper_action_set("thesis6")
    assert [(int(i), float(p), float(d)) for i, _, p, d in rows] == [
        (i, a.power, a.angle) for i, a in enumerate(table)]
    env = penaltyzoo.raw_env()
    assert env.observation_space(KEEPER).shape == (25,)
    assert penaltyzoo.raw_env(keeper_observation="kinematic").observation_space(
        KEEPER).shape == (9,)
    assert env.observation_space(KICKER).shape == (3,)
    box = env.action_space(KICKER)
    assert box.low.tolist() == [-60.0, 0.0] and box.high.tolist() == [60.0, 100.0]
    aim = penaltyzoo.raw_env(kicker_actions="aim", kicker_aims=3, kicker_powers=[40.0, 100.0])
    assert [a.power for a in aim.kicker_action_table] == [40.0] * 3 + [100.0] * 3  # p * aims + a
    assert aim.kicker_action_table[0].angle < 0 < aim.kicker_action_table[2].angle
