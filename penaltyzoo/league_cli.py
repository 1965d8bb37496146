"""``penaltyzoo league``: placeholder until the league lands."""

from __future__ import annotations

import argparse


def add_league_parser(sub: argparse._SubParsersAction) -> None:
    return None
