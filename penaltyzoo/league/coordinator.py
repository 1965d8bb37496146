"""League-style self-play: populations of keepers and kickers, learners among them, frozen
snapshots of the learners joining as they train, and every frozen pair evaluated for the
payoff matrix.

Everything lives in one folder per league, as a training run's does (:mod:`penaltyzoo.train.run`)::

    RUN_DIR/config.toml       the resolved config
    RUN_DIR/state.json        progress: the commit point of each generation
    RUN_DIR/checkpoints/      <learner>@v<k>.ckpt, one per version still needed, and fixed
                              entries' checkpoints
    RUN_DIR/records/          the trial records of every match (records.RecordWriter)
    RUN_DIR/summary.json      the headline numbers, written when the league ends

**A generation** is one batch of tasks (:mod:`.tasks`): for each learner, in config
order, its ``matches_per_generation`` matches against opponents the matchmaker drew
(:mod:`.matchmaking`), played in one task while it learns, against frozen copies of the
opponents; and the evaluation matches of the pairs of frozen entries not yet evaluated.  The
tasks run on a backend (:mod:`.backends`) in any order on any number of workers; their results
are applied here, in task order: trial records, ratings (:mod:`.ratings`), win rates, the
learners' new weights.  Then learners are snapshotted and state.json is written.

**Determinism.**  Every seed derives from the league's seed and names only: a match's from
(generation, match index), an evaluation's from its pair, a learner's set-up from its name, the
matchmaker's from (generation, learner).  A task's result depends only on the task, and the
coordinator applies results in a fixed order, so the same seed gives the same league on any
backend with any number of workers, and a task re-run after its worker died gives what the
first run would have.

**Resume.**  An interrupted league (Ctrl-C, SIGTERM, or killed) starts again from its last
state.json: records after it are dropped and the generation is played again.

Records: ``phase`` is the generation (``g0003``; the closing evaluations ``final``); ``keeper``
and ``kicker`` hold entry names with versions (``dqn@v3``); the extra columns ``generation``,
``match``, ``kind`` (``train`` | ``eval``) and ``learner`` (the label of the agent that learned
during the trial, or empty) say which match a trial belongs to.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from penaltyzoo.core.files import atomic_write_bytes
from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.league.backends import Backend, make_backend
from penaltyzoo.league.config import LeagueConfig, Member, load_league_config
from penaltyzoo.league.matchmaking import WinRates, choose_opponents
from penaltyzoo.league.ratings import Ratings
from penaltyzoo.league.tasks import (
    AgentPayload,
    MatchPlan,
    Task,
    TaskResult,
    checkpoint_bytes,
    run_task,
)
from penaltyzoo.play.agent import build_agent
from penaltyzoo.play.match import full_record
from penaltyzoo.play.records import RecordWriter, truncate_records
from penaltyzoo.train.config import config_to_dict
from penaltyzoo.train.run_folder import RunFolder, StopFlag, comparable

STATE_VERSION = 1
FINAL_PHASE = "final"
POPULATIONS = ("keeper", "kicker")


def other(population: str) -> str:
    return "kicker" if population == "keeper" else "keeper"


@dataclass
class Entry:
    """A frozen member of a population: a fixed agent or a learner's snapshot."""

    name: str                   # unique; a snapshot's is "<learner>@v<version>"
    population: str
    spec: str
    args: dict[str, Any]
    checkpoint: str | None      # file in checkpoints/, None: built fresh (a scripted agent)
    source: str                 # the config member it comes from
    version: int | None         # the learner's version, None for a fixed entry
    generation: int             # generations played when it joined (0: from the start)
    in_pool: bool = True        # may be drawn as a training opponent


@dataclass
class Learner:
    """A training member: its current weights are version ``version``."""

    name: str
    population: str
    version: int
    checkpoint: str
    initial: str                # the weights it started from (for reset_on_snapshot)
    setup_seed: int

    @property
    def label(self) -> str:
        return f"{self.name}@v{self.version}"


def _saved_config(path: Path) -> dict[str, Any]:
    # through today's schema, as a training run's resume does: fields added since the league
    # began take their defaults on both sides of the comparison
    return config_to_dict(load_league_config(path))


def default_league_dir(cfg: LeagueConfig, seed: int, root: str | Path = "runs") -> Path:
    return Path(root) / f"{cfg.name}-seed{seed}"


class League:
    """Run (or resume) the league ``cfg`` describes, in ``run_dir``."""

    def __init__(self, cfg: LeagueConfig, run_dir: str | Path, seed: int | None = None,
                 progress: bool = True, command: str = "", backend: Backend | None = None,
                 stop_after: int | None = None, echo: Callable[[str], None] | None = None
                 ) -> None:
        self.cfg = cfg
        self.seed = cfg.seed if seed is None else int(seed)
        self.dir = Path(run_dir)
        self.folder = RunFolder(self.dir, "league", "league", STATE_VERSION, kind="league")
        self.progress = progress
        self.command = command
        self.backend = backend
        self.stop_after = stop_after          # stop (as if interrupted) after this many gens
        self.echo = echo
        self.env_kwargs = cfg.resolved_env()
        self.members = {m.name: m for m in (*cfg.keepers, *cfg.kickers)}
        self._bytes_cache: dict[str, bytes] = {}

    # ------------------------------------------------------------------ folder and state
    def _resolved(self) -> dict[str, Any]:
        d = config_to_dict(self.cfg)
        d["seed"] = self.seed
        return d

    @staticmethod
    def _identity(d: dict[str, Any]) -> Any:
        # how the league runs (backend, workers, printing) does not change what it computes
        return comparable({k: v for k, v in d.items() if k != "run"})

    def _write_checkpoint(self, name: str, data: bytes) -> str:
        atomic_write_bytes(self.folder.checkpoint(name), data)
        self._bytes_cache[name] = data
        return name

    def _read_checkpoint(self, name: str | None) -> bytes | None:
        if name is None:
            return None
        if name not in self._bytes_cache:
            self._bytes_cache[name] = self.folder.checkpoint(name).read_bytes()
        return self._bytes_cache[name]

    def _initial_state(self) -> dict[str, Any]:
        """Learners at version 0, fixed entries, initial snapshots, everyone rated."""
        env = raw_env(**self.env_kwargs)
        entries: list[Entry] = []
        learners: list[Learner] = []
        ratings = Ratings(self.cfg.ratings.model, self.cfg.ratings.tau)
        for population in POPULATIONS:
            for m in self.cfg.members(population):
                if m.learner:
                    seed = derive_seed(self.seed, "learner", m.name)
                    agent = build_agent(m.spec, population, env, seed, **m.args)
                    if m.checkpoint is not None:
                        agent.load(m.checkpoint)
                    file = self._write_checkpoint(f"{m.name}@v0.ckpt", checkpoint_bytes(agent))
                    learners.append(Learner(m.name, population, 0, file, file, seed))
                    ratings.add(m.name, population, frozen=False)
                    if (m.snapshots or self.cfg.snapshots).initial:
                        entries.append(self._snapshot_entry(learners[-1], m, 0))
                        ratings.add(entries[-1].name, population, frozen=True, like=m.name)
                else:
                    file = None
                    if m.checkpoint is not None:
                        file = self._write_checkpoint(f"{m.name}.ckpt",
                                                      Path(m.checkpoint).read_bytes())
                    entries.append(Entry(m.name, population, m.spec, dict(m.args), file,
                                         m.name, None, 0, m.in_pool))
                    ratings.add(m.name, population, frozen=True)
        if self.cfg.league.probe_shots:
            from penaltyzoo.envs.actions import shot_label

            for shot in env.kicker_action_table:
                label = shot_label(shot.angle, shot.power)
                entries.append(Entry(label, "kicker", "fixed",
                                     {"angle": shot.angle, "power": shot.power},
                                     None, "probe_shots", None, 0, False))
                ratings.add(label, "kicker", frozen=True)
        env.close()
        state = {"version": STATE_VERSION, "kind": "league", "stage": "train", "generation": 0,
                 "trial": 0, "entries": [asdict(e) for e in entries],
                 "learners": [asdict(x) for x in learners], "ratings": ratings.state_dict(),
                 "win_rates": {x.name: {} for x in learners}, "payoff": {},
                 "learner_stats": {}, "wall_seconds": 0.0, "interruptions": 0}
        state["pending"] = self._pending(entries, state["payoff"])
        return state

    @staticmethod
    def _snapshot_entry(learner: Learner, member: Member, generation: int) -> Entry:
        return Entry(learner.label, learner.population, member.spec, dict(member.args),
                     learner.checkpoint, learner.name, learner.version, generation,
                     member.in_pool)

    @staticmethod
    def _pending(entries: Sequence[Entry], payoff: dict[str, dict[str, list[int]]]
                 ) -> list[list[str]]:
        """Pairs of frozen entries not evaluated yet, keepers then kickers in entry order."""
        keepers = [e.name for e in entries if e.population == "keeper"]
        kickers = [e.name for e in entries if e.population == "kicker"]
        return [[k, c] for k in keepers for c in kickers if c not in payoff.get(k, {})]

    def _load_state(self, state: dict[str, Any]) -> None:
        self.state = state
        self.entries = [Entry(**e) for e in state["entries"]]
        self.learners = [Learner(**x) for x in state["learners"]]
        self.ratings = Ratings.from_state(state["ratings"])
        self.win_rates = {
            name: WinRates((self.members[name].matchmaking or self.cfg.matchmaking).pfsp_window,
                           history)
            for name, history in state["win_rates"].items()}

    def _commit(self) -> None:
        """state.json (atomically) after the generation's records and checkpoints, then remove
        the checkpoints nothing refers to any more."""
        s = self.state
        s["entries"] = [asdict(e) for e in self.entries]
        s["learners"] = [asdict(x) for x in self.learners]
        s["ratings"] = self.ratings.state_dict()
        s["win_rates"] = {k: w.state_dict() for k, w in self.win_rates.items()}
        s["wall_seconds"] = s.get("wall_seconds", 0.0) + self._lap()
        self.folder.write_state(s)
        keep = {e.checkpoint for e in self.entries} | {x.checkpoint for x in self.learners} | {
            x.initial for x in self.learners}
        for name in self.folder.prune_checkpoints(keep):
            self._bytes_cache.pop(name, None)

    def _lap(self) -> float:
        now = time.perf_counter()
        lap, self._t0 = now - self._t0, now
        return lap

    # ------------------------------------------------------------------ the run
    def run(self) -> dict[str, Any]:
        """Play the league to its end (or to an interruption); returns the summary."""
        from penaltyzoo.league.metrics import summarise

        state = self.folder.open(self._resolved(), _saved_config, self._identity)
        if state is not None and state["stage"] == "done" and self.folder.has_summary():
            return self.folder.read_summary()
        self._t0 = time.perf_counter()
        if state is None:
            state = self._initial_state()
            self.folder.write_state(state)
        elif state["stage"] != "done":
            state["interruptions"] = state.get("interruptions", 0) + 1
            truncate_records(self.dir, state["trial"])
        self._load_state(state)
        own_backend = self.backend is None
        backend = self.backend or make_backend(self.cfg.run.backend, self.cfg.run.workers,
                                               self.cfg.run.ray_address, self.cfg.run.max_retries)
        self.writer = RecordWriter(self.dir, self.cfg.run.flush_every)
        bar = self._bar()
        played = 0
        try:
            with StopFlag(self.stop_after) as stop:
                while self.state["stage"] != "done":
                    if stop.due(played):
                        return self._interrupted()
                    if self.state["stage"] == "train":
                        self._generation(backend)
                    else:
                        self._closing(backend)
                    played += 1
                    self._commit()
                    self._tick(bar)
            self.writer.close()
            # done; the summary last, so a league stopped while writing it just writes it again
            summary = summarise(self.dir, self.cfg, self.state, self.seed, self.command,
                                backend)
            self.folder.write_summary(summary)
            return summary
        finally:
            self.writer.close()
            if bar is not None:
                bar.close()
            if own_backend:
                backend.close()

    def _interrupted(self) -> dict[str, Any]:
        return {"status": "interrupted", "run_dir": str(self.dir),
                "generation": self.state["generation"],
                "resume": self.folder.resume_command}

    # ------------------------------------------------------------------ one generation
    def _payload(self, who: Entry | Learner, learning: bool = False) -> AgentPayload:
        """What a worker needs to build ``who``.  A learning agent's records say so: ``dqn@v3+``
        is dqn learning on from version 3, ``dqn@v3`` the frozen version 3."""
        if isinstance(who, Learner):
            m = self.members[who.name]
            return AgentPayload(who.label + ("+" if learning else ""), m.spec, dict(m.args),
                                self._read_checkpoint(who.checkpoint), who.setup_seed)
        return AgentPayload(who.name, who.spec, dict(who.args),
                            self._read_checkpoint(who.checkpoint), 0)

    def _candidates(self, learner: Learner) -> tuple[list[str], list[str]]:
        """(learners to self-play, pool entries) the matchmaker may draw for ``learner``."""
        m = self.members[learner.name]
        opp = other(learner.population)
        rivals = [x for x in self.learners if x.population == opp]
        if m.opponents:
            latest = [x.name for x in rivals if x.name in m.opponents]
            pool = [e.name for e in self.entries if e.population == opp and e.version is None
                    and e.name in m.opponents]
        elif m.role == "exploiter":
            latest = [x.name for x in rivals if self.members[x.name].role == "main"]
            pool = []
        else:
            latest = [x.name for x in rivals if self.members[x.name].role == "main"]
            pool = [e.name for e in self.entries if e.population == opp and e.in_pool]
        return latest, pool

    def _generation(self, backend: Backend) -> None:
        g = self.state["generation"]
        n = self.cfg.league.matches_per_generation
        by_name = {e.name: e for e in self.entries}
        learners = {x.name: x for x in self.learners}
        tasks: list[Task] = []
        ids: dict[int, tuple[str, str]] = {}      # match index -> rated (keeper, kicker)
        index = 0
        for learner in self.learners:
            m = self.members[learner.name]
            mm = m.matchmaking or self.cfg.matchmaking
            latest, pool = self._candidates(learner)
            rng = np.random.default_rng(derive_seed(self.seed, "matchmaking", g, learner.name))
            picks = choose_opponents(rng, n, mm.model_dump(), latest, pool,
                                     self.win_rates[learner.name].rate, mm.pfsp_weighting,
                                     mm.pfsp_p)
            plans = []
            for pick in picks:
                # a learner's latest weights are rated as the learner, an entry as itself
                opponent = learners[pick.opponent] if pick.mode == "self_play" else (
                    by_name[pick.opponent])
                plans.append(MatchPlan(index, self._payload(opponent),
                                       derive_seed(self.seed, "match", g, index),
                                       self.cfg.league.trials_per_match))
                pair = (learner.name, opponent.name)
                ids[index] = pair if learner.population == "keeper" else pair[::-1]
                index += 1
            tasks.append(Task(f"g{g:04d}/{learner.name}", self.env_kwargs, learner.population,
                              self._payload(learner, learning=True), True, tuple(plans)))
        tasks += self._eval_tasks(f"g{g:04d}", index, ids)
        results = backend.map(run_task, tasks)

        shares: dict[str, list[int]] = {}
        owners = list(self.learners)        # the first tasks are the learners', in order
        for i, (task, result) in enumerate(zip(tasks, results, strict=True)):
            self._apply(task, result, f"g{g:04d}", g, ids)
            if task.learn:
                learner = owners[i]
                shares[learner.name] = [
                    sum(sum(self._won(learner.population, mr.rows)) for mr in result.matches),
                    sum(len(mr.rows) for mr in result.matches)]
                learner.version += 1
                learner.checkpoint = self._write_checkpoint(f"{learner.label}.ckpt",
                                                            result.checkpoint)
                self.state["learner_stats"][learner.name] = result.stats
        self.state["generation"] = g + 1
        self._snapshots(g + 1, shares)
        if g + 1 >= self.cfg.league.generations:
            self.state["stage"] = FINAL_PHASE

    @staticmethod
    def _won(population: str, rows: Sequence[dict[str, Any]]) -> list[int]:
        if population == "keeper":
            return [int(r["outcome"] != "goal") for r in rows]
        return [int(r["outcome"] == "goal") for r in rows]

    def _eval_tasks(self, phase: str, first_index: int, ids: dict[int, tuple[str, str]]
                    ) -> list[Task]:
        """One task per keeper entry with pairs pending: it plays each pending kicker."""
        by_name = {e.name: e for e in self.entries}
        tasks, index = [], first_index
        keepers = list(dict.fromkeys(k for k, _ in self.state["pending"]))
        for keeper in keepers:
            plans = []
            for k, kicker in self.state["pending"]:
                if k != keeper:
                    continue
                plans.append(MatchPlan(index, self._payload(by_name[kicker]),
                                       derive_seed(self.seed, "eval", keeper, kicker),
                                       self.cfg.league.eval_trials))
                ids[index] = (keeper, kicker)
                index += 1
            tasks.append(Task(f"{phase}/eval/{keeper}", self.env_kwargs, "keeper",
                              self._payload(by_name[keeper]), False, tuple(plans)))
        return tasks

    def _apply(self, task: Task, result: TaskResult, phase: str, generation: int,
               ids: dict[int, tuple[str, str]]) -> None:
        """One task's records, ratings, win rates and payoff counts, in match order."""
        learner = task.agent.label if task.learn else ""
        for mr in result.matches:
            for row in mr.rows:
                rec = full_record(row, run=self.dir.name, phase=phase,
                                  trial=self.state["trial"], seed=row["seed"],
                                  keeper=mr.keeper, kicker=mr.kicker)
                rec.update(generation=generation, match=mr.index,
                           kind="train" if task.learn else "eval", learner=learner)
                self.writer.append(rec)
                self.state["trial"] += 1
            keeper_won = [r["outcome"] != "goal" for r in mr.rows]
            keeper_id, kicker_id = ids[mr.index]
            self.ratings.rate_trials(keeper_id, kicker_id, keeper_won)
            if task.learn:
                me, opponent = ((keeper_id, kicker_id) if task.role == "keeper"
                                else (kicker_id, keeper_id))
                won = self._won(task.role, mr.rows)
                self.win_rates[me].add(opponent, sum(won) / max(1, len(won)))
            else:
                counts = self.state["payoff"].setdefault(mr.keeper, {}).setdefault(
                    mr.kicker, [0, 0])
                counts[0] += len(mr.rows)
                counts[1] += sum(keeper_won)
                self.state["pending"] = [p for p in self.state["pending"]
                                         if p != [mr.keeper, mr.kicker]]

    def _snapshots(self, generation: int, shares: dict[str, list[int]]) -> None:
        final = generation >= self.cfg.league.generations
        for learner in self.learners:
            m = self.members[learner.name]
            s = m.snapshots or self.cfg.snapshots
            won, n = shares.get(learner.name, [0, 0])
            beat = s.win_rate is not None and n > 0 and won / n >= s.win_rate
            due = s.every > 0 and generation % s.every == 0
            if not (final or beat or due):
                continue
            entry = self._snapshot_entry(learner, m, generation)
            self.entries.append(entry)
            self.ratings.add(entry.name, learner.population, frozen=True, like=learner.name)
            if m.reset_on_snapshot and not final:
                learner.version += 1
                learner.checkpoint = self._write_checkpoint(
                    f"{learner.label}.ckpt", self._read_checkpoint(learner.initial))
        self.state["pending"] = self._pending(self.entries, self.state["payoff"])

    def _closing(self, backend: Backend) -> None:
        """After the last generation: evaluate the pairs the last snapshots made."""
        ids: dict[int, tuple[str, str]] = {}
        tasks = self._eval_tasks(FINAL_PHASE, 0, ids)
        results = backend.map(run_task, tasks)
        for task, result in zip(tasks, results, strict=True):
            self._apply(task, result, FINAL_PHASE, self.state["generation"], ids)
        self.state["stage"] = "done"

    # ------------------------------------------------------------------ progress
    def _bar(self):
        if not self.progress:
            return None
        from tqdm.auto import tqdm

        total = self.cfg.league.generations + 1
        done = self.state["generation"] + (self.state["stage"] == "done")
        return tqdm(total=total, initial=done, desc=self.cfg.name, unit="gen",
                    dynamic_ncols=True, leave=True)

    def _tick(self, bar) -> None:
        from penaltyzoo.league.metrics import live_metrics

        metrics = live_metrics(self.entries, self.state["payoff"], self.cfg)
        if bar is not None:
            bar.update(1)
            post = {"trials": self.state["trial"], "entries": len(self.entries)}
            for key in ("keeper", "kicker"):
                if metrics.get(f"latest_{key}_exploitability") is not None:
                    post[f"expl_{key}"] = f"{metrics[f'latest_{key}_exploitability']:.2f}"
            bar.set_postfix(post, refresh=False)
        g = self.state["generation"]
        if self.echo is not None and (g % self.cfg.run.summary_every == 0
                                      or self.state["stage"] == "done"):
            from penaltyzoo.league.metrics import summary_text

            text = summary_text(self, metrics)
            if bar is not None:
                bar.write(text)             # above the progress bar, not through it
            else:
                self.echo(text)
