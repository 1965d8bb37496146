"""Applying a generation's results to the league, in task order whatever order they finished
in: the trial records, the ratings (trial by trial), the learners' win rates, the payoff counts
of evaluated pairs, the learners' new weights; then the snapshots the generation earned."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from penaltyzoo.core.outcomes import keeper_won
from penaltyzoo.league.run.checkpoint_store import CheckpointStore
from penaltyzoo.league.run.config import LeagueConfig
from penaltyzoo.league.run.entries import Learner, pending_pairs, snapshot_entry
from penaltyzoo.league.run.generation import MatchIds, next_checkpoint
from penaltyzoo.league.run.league_state import LeagueState
from penaltyzoo.league.run.refinement import with_refinement
from penaltyzoo.league.workers.tasks import Task, TaskResult
from penaltyzoo.play.match import full_record
from penaltyzoo.play.records import RecordWriter


def wins(population: str, rows: Sequence[Mapping[str, Any]]) -> list[int]:
    """1 for each trial ``population``'s player won, else 0."""
    if population == "keeper":
        return [int(keeper_won(r["outcome"])) for r in rows]
    return [int(not keeper_won(r["outcome"])) for r in rows]


class Results:
    """Applies tasks' results to ``state``; the records go to ``writer`` as run ``run``."""

    def __init__(self, state: LeagueState, writer: RecordWriter, run: str,
                 store: CheckpointStore) -> None:
        self.state = state
        self.writer = writer
        self.run = run
        self.store = store

    def apply(self, task: Task, result: TaskResult, phase: str, generation: int,
              ids: MatchIds) -> None:
        """One task's records, ratings, win rates and payoff counts, in match order."""
        state = self.state
        learner = task.agent.label if task.learn else ""
        for mr in result.matches:
            for row in mr.rows:
                rec = full_record(row, run=self.run, phase=phase, trial=state.trial,
                                  seed=row["seed"], keeper=mr.keeper, kicker=mr.kicker)
                rec.update(generation=generation, match=mr.index,
                           kind="train" if task.learn else "eval", learner=learner)
                self.writer.append(rec)
                state.trial += 1
            won = [keeper_won(r["outcome"]) for r in mr.rows]
            keeper_id, kicker_id = ids[mr.index]
            state.ratings.rate_trials(keeper_id, kicker_id, won)
            if task.learn:
                me, opponent = ((keeper_id, kicker_id) if task.role == "keeper"
                                else (kicker_id, keeper_id))
                mine = wins(task.role, mr.rows)
                state.win_rates[me].add(opponent, sum(mine) / max(1, len(mine)))
            else:
                counts = state.payoff.setdefault(mr.keeper, {}).setdefault(mr.kicker, [0, 0])
                counts[0] += len(mr.rows)
                counts[1] += sum(won)
                state.pending = [p for p in state.pending if p != [mr.keeper, mr.kicker]]

    def learned(self, learner: Learner, result: TaskResult) -> list[int]:
        """A learning task's new weights become the learner's next version; returns its
        [trials won, trials] over the generation."""
        share = [sum(sum(wins(learner.population, mr.rows)) for mr in result.matches),
                 sum(len(mr.rows) for mr in result.matches)]
        name = next_checkpoint(learner)     # the task saved its checkpoint under this name
        learner.version += 1
        learner.checkpoint = self.store.write(name, result.checkpoint, result.side,
                                              result.files)
        self.store.note_weights(learner.checkpoint, result.frozen)
        self.state.learner_stats[learner.name] = result.stats
        return share


def take_snapshots(state: LeagueState, cfg: LeagueConfig, generation: int,
                   shares: Mapping[str, Sequence[int]], store: CheckpointStore) -> None:
    """Freeze each learner that is due (its schedule, its win rate over the generation, or the
    end of the league), reset the ones that start again after a snapshot, and list the pairs
    the new entries make as pending."""
    final = generation >= cfg.league.generations
    for learner in state.learners:
        m = cfg.member(learner.name)
        s = cfg.snapshots_of(learner.name)
        won, n = shares.get(learner.name, [0, 0])
        beat = s.win_rate is not None and n > 0 and won / n >= s.win_rate
        due = s.every > 0 and generation % s.every == 0
        if not (final or beat or due):
            continue
        # the snapshot plays from the learner's weights alone, not its replay
        entry = snapshot_entry(learner, m, generation,
                               store.snapshot(learner.checkpoint, learner.label))
        state.entries.append(entry)
        state.ratings.add(entry.name, learner.population, frozen=True, like=learner.name)
        if m.reset_on_snapshot and not final:
            learner.version += 1
            learner.checkpoint = store.write(f"{learner.label}.ckpt",
                                             store.read(learner.initial))
    store.end_generation()
    state.pending = with_refinement(pending_pairs(state.entries, state.payoff), state.entries,
                                    state.payoff, cfg.league.refine_trials)
