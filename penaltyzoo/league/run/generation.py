"""What a generation plays: its tasks, built from the league's state.

For each learner, in config order, one learning task: its ``matches_per_generation`` matches
against opponents the matchmaker drew (:mod:`penaltyzoo.league.run.matchmaking`); then one
evaluation task per keeper entry with pairs pending, playing each pending kicker.  Every seed
derives from the league's seed and names only (a match's from its generation and index, an
evaluation's from its pair, the matchmaker's from the generation and the learner), so the tasks
are the same whoever builds them, on whatever backend they run.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.league.run.checkpoint_store import CheckpointStore
from penaltyzoo.league.run.config import LeagueConfig
from penaltyzoo.league.run.entries import Entry, Learner, other
from penaltyzoo.league.run.league_state import LeagueState
from penaltyzoo.league.run.matchmaking import Pick
from penaltyzoo.league.run.meta_strategy import meta_picks, nash_of_pool
from penaltyzoo.league.workers.tasks import AgentPayload, MatchPlan, Task

# match index -> the rated (keeper, kicker) of the match
MatchIds = dict[int, tuple[str, str]]


def next_checkpoint(learner: Learner) -> str:
    """The file of the version a learner's task makes (:meth:`Results.learned` writes it)."""
    return f"{learner.name}@v{learner.version + 1}.ckpt"


class Planner:
    """Builds a league's tasks; ``store`` gives the checkpoints the tasks carry."""

    def __init__(self, cfg: LeagueConfig, seed: int, env_kwargs: dict[str, Any],
                 store: CheckpointStore) -> None:
        self.cfg = cfg
        self.seed = seed
        self.env_kwargs = env_kwargs
        self.store = store

    def payload(self, who: Entry | Learner, learning: bool = False) -> AgentPayload:
        """What a worker needs to build ``who``.  A learning agent's records say so: ``dqn@v3+``
        is dqn learning on from version 3, ``dqn@v3`` the frozen version 3."""
        if isinstance(who, Learner):
            m = self.cfg.member(who.name)
            return AgentPayload(who.label + ("+" if learning else ""), m.spec, dict(m.args),
                                self.store.read(who.checkpoint), who.setup_seed, who.name,
                                who.checkpoint, self.store.read_files(who.checkpoint))
        return AgentPayload(who.name, who.spec, dict(who.args),
                            self.store.read(who.checkpoint), 0, who.source,
                            who.checkpoint or "", self.store.read_files(who.checkpoint))

    def candidates(self, learner: Learner, state: LeagueState) -> tuple[list[str], list[str]]:
        """(learners to self-play, pool entries) the matchmaker may draw for ``learner``."""
        m = self.cfg.member(learner.name)
        opp = other(learner.population)
        rivals = [x for x in state.learners if x.population == opp]
        mains = [x.name for x in rivals if self.cfg.member(x.name).role == "main"]
        if m.opponents:
            latest = [x.name for x in rivals if x.name in m.opponents]
            pool = [e.name for e in state.entries if e.population == opp and e.version is None
                    and e.name in m.opponents]
        elif m.role == "exploiter":
            latest, pool = mains, []
        else:
            latest = mains
            pool = [e.name for e in state.entries if e.population == opp and e.in_pool]
        return latest, pool

    def _picks(self, learner: Learner, state: LeagueState, generation: int) -> list[Pick]:
        mm = self.cfg.matchmaking_of(learner.name)
        latest, pool = self.candidates(learner, state)
        rng = np.random.default_rng(derive_seed(self.seed, "matchmaking", generation,
                                                learner.name))
        return meta_picks(mm.meta_strategy, rng, self.cfg.league.matches_per_generation,
                          mm.model_dump(), latest, pool, state.win_rates[learner.name].rate,
                          lambda: nash_of_pool(state.entries, state.payoff,
                                               other(learner.population)))

    def generation(self, state: LeagueState, generation: int) -> tuple[list[Task], MatchIds]:
        """Generation ``generation``'s tasks: the learners' (in order), then the evaluations;
        and who is rated in each match."""
        g = generation
        by_name = {e.name: e for e in state.entries}
        learners = {x.name: x for x in state.learners}
        tasks: list[Task] = []
        ids: MatchIds = {}
        index = 0
        for learner in state.learners:
            plans = []
            trials = (self.cfg.member(learner.name).trials_per_match
                      or self.cfg.league.trials_per_match)
            for pick in self._picks(learner, state, g):
                # a learner's latest weights are rated as the learner, an entry as itself
                opponent = learners[pick.opponent] if pick.mode == "self_play" else (
                    by_name[pick.opponent])
                plans.append(MatchPlan(index, self.payload(opponent),
                                       derive_seed(self.seed, "match", g, index), trials))
                pair = (learner.name, opponent.name)
                ids[index] = pair if learner.population == "keeper" else pair[::-1]
                index += 1
            tasks.append(Task(f"g{g:04d}/{learner.name}", self.env_kwargs, learner.population,
                              self.payload(learner, learning=True), True, tuple(plans),
                              save_as=next_checkpoint(learner)))
        tasks += self.evaluations(state, f"g{g:04d}", index, ids)
        return tasks, ids

    def evaluations(self, state: LeagueState, phase: str, first_index: int, ids: MatchIds
                    ) -> list[Task]:
        """One task per pending pair (a frozen keeper against a frozen kicker, one match).

        One a pair, not one a keeper with all its pending kickers: the workers' share of a
        generation is then packed in small pieces around the learners' long tasks, where a
        keeper's 17 matches in one task left a worker idle behind it (a pair's match is the
        same in either packing: frozen players are reseeded for every match)."""
        by_name = {e.name: e for e in state.entries}
        pending = state.pending
        tasks, index = [], first_index
        # keeper by keeper, in the order they first appear (the match numbering of records)
        pairs = [(k, c) for keeper in dict.fromkeys(k for k, _ in pending)
                 for k, c in pending if k == keeper]
        payoff = state.payoff
        for keeper, kicker in pairs:
            # a pair evaluated again (refinement) plays fresh seeds: its trials so far name them
            done = payoff.get(keeper, {}).get(kicker, [0, 0])[0]
            seed = (derive_seed(self.seed, "eval", keeper, kicker) if not done
                    else derive_seed(self.seed, "eval", keeper, kicker, done))
            plan = MatchPlan(index, self.payload(by_name[kicker]), seed,
                             self.cfg.league.eval_trials)
            ids[index] = (keeper, kicker)
            index += 1
            tasks.append(Task(f"{phase}/eval/{keeper}/{kicker}", self.env_kwargs, "keeper",
                              self.payload(by_name[keeper]), False, (plan,),
                              engine=self.cfg.run.engine))
        return tasks
