"""A league read back from its folder: its config, its entries, and the Nash mixtures of its
payoff matrix, for what comes after the league (mixture agents, exploitability).

It reads only what the league saved (``config.toml``, ``state.json``, ``checkpoints/``), as the
league's state stood at its last commit, so it works on a finished league and on a running or
interrupted one alike.  The folder is untrusted input: its state is checked
(:mod:`penaltyzoo.league.run.folder_trust`) before anything in it is used, and each checkpoint is
read from ``checkpoints/`` only and checked against its recorded SHA-256.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from penaltyzoo.league.run.config import LeagueConfig, Member
from penaltyzoo.league.run.folder_trust import (
    read_league_config,
    read_league_state,
    read_trusted_checkpoint,
    read_trusted_files,
    trusted_checkpoint,
)
from penaltyzoo.league.run.league_state import LeagueState
from penaltyzoo.league.run.metrics import league_game
from penaltyzoo.league.run.state import read_state

POPULATIONS = ("keeper", "kicker")


@dataclass(frozen=True)
class MixedEntry:
    """A frozen entry of a league with its weight in the league's Nash mixture."""

    name: str
    spec: str
    args: dict[str, Any]
    checkpoint: Path | None     # None: built fresh (a scripted entry)
    weight: float


class SavedLeague:
    """The league in ``run_dir``."""

    def __init__(self, run_dir: str | Path) -> None:
        self.dir = Path(run_dir)
        state_path, cfg_path = self.dir / "state.json", self.dir / "config.toml"
        if not state_path.is_file() or not cfg_path.is_file():
            raise ValueError(f"{self.dir} is not a league folder (it needs config.toml and "
                             "state.json, as `penaltyzoo league` writes them)")
        self.cfg: LeagueConfig = read_league_config(self.dir)
        self.state: LeagueState = read_state(read_league_state(self.dir), self.cfg)
        self.game = league_game(self.state.entries, self.state.payoff)
        if not self.game:
            raise ValueError(f"the league in {self.dir} has no complete payoff matrix yet "
                             "(no pair of frozen entries evaluated); let it play a generation")

    @property
    def env_kwargs(self) -> dict[str, Any]:
        """The env the league played in."""
        return self.cfg.resolved_env()

    @property
    def value(self) -> float:
        """The value of the league's own payoff matrix (its Nash keeper's save rate there)."""
        return float(self.game["value"])

    def mixture(self, population: str) -> list[MixedEntry]:
        """The entries of ``population`` in the league's Nash mixture, with their weights."""
        if population not in POPULATIONS:
            raise ValueError(f"population must be one of {list(POPULATIONS)}, got "
                             f"{population!r}")
        weights = self.game[f"{population}_mix"]
        entries = {e.name: e for e in self.state.entries}
        out = []
        for name, weight in weights.items():
            if weight <= 1e-9:
                continue
            e = entries[name]
            ckpt = trusted_checkpoint(self.dir, e.checkpoint) if e.checkpoint else None
            out.append(MixedEntry(name, e.spec, dict(e.args), ckpt, float(weight)))
        total = sum(m.weight for m in out)
        return [MixedEntry(m.name, m.spec, m.args, m.checkpoint, m.weight / total) for m in out]

    def checkpoint_bytes(self, entry: MixedEntry) -> bytes:
        """The bytes of ``entry``'s checkpoint, checked against the SHA-256 the state
        recorded (``ValueError`` naming the file if they differ)."""
        if entry.checkpoint is None:
            raise ValueError(f"entry {entry.name} has no checkpoint (it is built fresh)")
        return read_trusted_checkpoint(self.dir, self.state.checksums, entry.checkpoint.name)

    def side_files(self, entry: MixedEntry) -> dict[str, bytes]:
        """The side files ``entry``'s checkpoint needs (replay segments, if it is a learner's
        whole checkpoint), each checked as :meth:`checkpoint_bytes` checks the checkpoint."""
        if entry.checkpoint is None:
            return {}
        return read_trusted_files(self.dir, self.state.checksums, self.state.checkpoint_files,
                                  entry.checkpoint.name)

    def main_learner(self, population: str) -> Member | None:
        """The population's first main learner in the pool (the one the headline reports)."""
        for m in self.cfg.members(population):
            if m.learner and m.role == "main" and m.in_pool:
                return m
        return None

    def training_trials(self) -> int:
        """The trials one learner trained for in this league: its budget, for comparison."""
        s = self.cfg.league
        return self.state.generation * s.matches_per_generation * s.trials_per_match
