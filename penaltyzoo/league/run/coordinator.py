"""League-style self-play: populations of keepers and kickers, learners among them, frozen
snapshots of the learners joining as they train, and every frozen pair evaluated for the
payoff matrix.

Everything lives in one folder per league, as a training run's does
(:mod:`penaltyzoo.train.run_folder`)::

    RUN_DIR/config.toml       the resolved config
    RUN_DIR/state.json        progress: the commit point of each generation
    RUN_DIR/checkpoints/      <learner>@v<k>.ckpt, one per version still needed, and fixed
                              entries' checkpoints
    RUN_DIR/records/          the trial records of every match (records.RecordWriter)
    RUN_DIR/summary.json      the headline numbers, written when the league ends

**A generation** is one batch of tasks (:mod:`.tasks`, built by :mod:`.generation`): for each
learner, in config order, its ``matches_per_generation`` matches against opponents the
matchmaker drew (:mod:`.matchmaking`), played in one task while it learns, against frozen copies
of the opponents; and the evaluation matches of the pairs of frozen entries not yet evaluated.
The tasks run on a backend (:mod:`.backends`) in any order on any number of workers; their
results are applied in task order (:mod:`.results`): trial records, ratings (:mod:`.ratings`),
win rates, the learners' new weights.  Then learners are snapshotted and state.json
(:mod:`.state`) is written.  The numbers the league shows and summarises (:mod:`.metrics`) are
computed from the state it has just written.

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
from collections.abc import Callable
from pathlib import Path
from typing import Any

from penaltyzoo.league.run.checkpoint_store import CheckpointStore
from penaltyzoo.league.run.config import LeagueConfig, load_league_config
from penaltyzoo.league.run.curves import league_board
from penaltyzoo.league.run.folder_trust import check_league_state
from penaltyzoo.league.run.generation import MatchIds, Planner
from penaltyzoo.league.run.league_state import STATE_VERSION, LeagueState
from penaltyzoo.league.run.meta_strategy import training_mixture
from penaltyzoo.league.run.metrics import summarise
from penaltyzoo.league.run.progress import league_bar, show_progress
from penaltyzoo.league.run.refinement import MAX_CLOSING_ROUNDS, refinement_pairs
from penaltyzoo.league.run.results import Results, take_snapshots
from penaltyzoo.league.run.state import initial_state, read_state
from penaltyzoo.league.run.state_schema import LeagueStateSchema, Stage
from penaltyzoo.league.workers.backends import Backend, make_backend
from penaltyzoo.league.workers.task_groups import map_tasks
from penaltyzoo.league.workers.tasks import AgentPayload, Task, run_task
from penaltyzoo.play.agent import resolve
from penaltyzoo.play.records import RecordWriter, truncate_records
from penaltyzoo.train.config import config_to_dict
from penaltyzoo.train.run_folder import RunExists, RunFolder, StopFlag, comparable
from penaltyzoo.train.tensorboard import Board

FINAL_PHASE: Stage = "final"
# where a generation's wall time goes: planning its tasks, the tasks on the backend, applying
# their results and snapshots, writing state.json (with the summary at the end)
PHASES = ("plan", "tasks", "apply", "commit")


def _saved_config(path: Path) -> dict[str, Any]:
    # through today's schema, as a training run's resume does: fields added since the league
    # began take their defaults on both sides of the comparison
    return config_to_dict(load_league_config(path))


def _identity(d: dict[str, Any]) -> Any:
    # how the league runs (backend, workers, printing) does not change what it computes
    return comparable({k: v for k, v in d.items() if k != "run"})


BUILT_IN = ("agents.", "penaltyzoo.")     # the modules of the package's own players


def _plug_in(spec: str) -> bool:
    factory = resolve(spec, "kicker")
    factory = getattr(factory, "func", factory)             # name:argument
    return not str(getattr(factory, "__module__", "")).startswith(BUILT_IN)


def first_shot_tasks(cfg: LeagueConfig, env_kwargs: dict[str, Any]) -> list[Task]:
    """A task a plug-in kicker member that plays no match: its worker checks the kicker's first
    shot against the env's action set (a Box kicker in a league of 'aim' shots is refused),
    where a plug-in's exception, hang or exit is contained and named; run before a new
    league's folder exists, so a refused config leaves none.  The package's own kickers are
    left to the check every task makes before its first trial."""
    return [Task(f"g0000/first-shot/{m.name}", dict(env_kwargs), "kicker",
                 AgentPayload(m.name, m.spec, dict(m.args), None, 0, m.name), False, ())
            for m in cfg.kickers if _plug_in(m.spec)]


def default_league_dir(cfg: LeagueConfig, seed: int, root: str | Path = "runs") -> Path:
    return Path(root) / f"{cfg.name}-seed{seed}"


class League:
    """Run (or resume) the league ``cfg`` describes, in ``run_dir``."""

    def __init__(self, cfg: LeagueConfig, run_dir: str | Path, seed: int | None = None,
                 progress: bool = True, command: str = "", backend: Backend | None = None,
                 stop_after: int | None = None, echo: Callable[[str], None] | None = None,
                 tensorboard: bool = True) -> None:
        self.cfg = cfg
        self.seed = cfg.seed if seed is None else int(seed)
        self.dir = Path(run_dir)
        self.progress = progress
        self.command = command
        self.backend = backend
        self.stop_after = stop_after          # stop (as if interrupted) after this many gens
        self.echo = echo
        self.tensorboard = tensorboard and cfg.run.tensorboard    # curves (train/tensorboard.py)
        self.env_kwargs = cfg.resolved_env()
        self.folder = RunFolder(self.dir, "league", "league", STATE_VERSION, kind="league",
                                schema=LeagueStateSchema)
        self.store = CheckpointStore(self.folder)
        self.planner = Planner(cfg, self.seed, self.env_kwargs, self.store)
        # wall seconds by phase in this process (not saved: benchmarks/league_speed.py reads it)
        self.phase_seconds = dict.fromkeys(PHASES, 0.0)

    def _resolved(self) -> dict[str, Any]:
        d = config_to_dict(self.cfg)
        d["seed"] = self.seed
        return d

    # ------------------------------------------------------------------ the run
    def run(self) -> dict[str, Any]:
        """Play the league to its end (or to an interruption); returns the summary."""
        own_backend = self.backend is None
        backend = self.backend or make_backend(self.cfg.run.backend, self.cfg.run.workers,
                                               self.cfg.run.ray_address, self.cfg.run.max_retries,
                                               self.cfg.run.task_timeout)
        try:
            if not self.folder.state_path.is_file() and not self._first_shots(backend):
                return {"status": "interrupted", "run_dir": str(self.dir), "generation": 0,
                        "resume": self.command or f"penaltyzoo league CONFIG --out {self.dir}"}
            # locked, and a league folder from its first write: state.json before any trial
            state = self.folder.open(self._resolved(), _saved_config, self._initial, _identity)
            try:
                return self._run(state, backend)
            finally:
                self.folder.close()
        finally:
            if own_backend:
                backend.close()

    def _first_shots(self, backend: Backend) -> bool:
        """A new league's kickers' first shots checked (:func:`first_shot_tasks`), before its
        folder exists: a refused kicker leaves none.  False if stopped meanwhile."""
        with StopFlag(terminate_now=True):
            try:
                backend.map(run_task, first_shot_tasks(self.cfg, self.env_kwargs))
            except KeyboardInterrupt:           # SIGTERM, or Ctrl-C: nothing to keep
                return False
        return True

    def _initial(self) -> dict[str, Any]:
        return initial_state(self.cfg, self.seed, self.env_kwargs, self.store).to_dict()

    def _run(self, data: dict[str, Any], backend: Backend) -> dict[str, Any]:
        if self.folder.resumed:
            try:        # payoffs, specs, a SHA-256 for every checkpoint: the folder is untrusted
                check_league_state(data, self.folder.state_path)
            except ValueError as err:
                raise RunExists(f"{err}; the league cannot be resumed: choose another --out"
                                ) from None
        self.state: LeagueState = read_state(data, self.cfg)
        state = self.state
        self.store.sums.update(state.checksums)      # checked on every load
        self.store.side.update(state.checkpoint_files)
        if self.folder.resumed:         # every file the state names, checked before any trial
            for name in sorted(self.store.needed(state.checkpoints())):
                self.store.read(name)
        if state.stage == "done" and self.folder.has_summary():
            return self.folder.read_summary()
        self._t0 = time.perf_counter()
        resumed = self.folder.resumed
        if resumed and state.stage != "done":
            state.interruptions += 1
            truncate_records(self.dir, state.trial)
        self.writer = RecordWriter(self.dir, self.cfg.run.flush_every)
        self.results = Results(self.state, self.writer, self.dir.name, self.store)
        bar = league_bar(self.progress, self.cfg, state)
        self.board = Board(self.dir, self.tensorboard, state.generation if resumed else None)
        try:
            try:
                if not self._play(backend, bar):
                    return self._interrupted()
            except KeyboardInterrupt:           # SIGTERM, or a second Ctrl-C
                return self._interrupted()
            self.writer.close()
            # done; the summary last, so a league stopped while writing it just writes it again
            t0 = time.perf_counter()
            summary = summarise(self.dir, self.cfg, self.state, self.seed, self.command,
                                backend)
            self.folder.write_summary(summary)
            self._time(commit=time.perf_counter() - t0)
            return summary
        finally:
            self.writer.close()
            self.board.close()
            if bar is not None:
                bar.close()

    def _play(self, backend: Backend, bar: Any) -> bool:
        """Generations, then the closing evaluations, each committed; False if stopped."""
        played = 0
        # SIGTERM stops at once (a generation may be long, or hang in a plug-in): the
        # workers are killed and the last committed generation stands
        with StopFlag(self.stop_after, terminate_now=True) as stop:
            while self.state.stage != "done":
                if stop.due(played):
                    return False
                if self.state.stage == "train":
                    self._generation(backend)
                else:
                    self._closing(backend)
                played += 1
                self._commit()
                show_progress(bar, self.state, self.cfg, self.echo)
                league_board(self.board, self.state, self.cfg)
        return True

    def _commit(self) -> None:
        """state.json (atomically) after the generation's records and checkpoints, then remove
        the checkpoints nothing refers to any more."""
        t0 = time.perf_counter()
        self.state.wall_seconds += self._lap()
        self.state.checksums = self.store.checksums(self.state.checkpoints())
        self.state.checkpoint_files = self.store.side_files(self.state.checkpoints())
        self.folder.write_state(self.state.to_dict())
        self.store.prune(self.state.checkpoints())
        self._time(commit=time.perf_counter() - t0)

    def _lap(self) -> float:
        now = time.perf_counter()
        lap, self._t0 = now - self._t0, now
        return lap

    def _interrupted(self) -> dict[str, Any]:
        return {"status": "interrupted", "run_dir": str(self.dir),
                "generation": self.state.generation,
                "resume": self.folder.resume_command}

    # ------------------------------------------------------------------ one generation
    def _generation(self, backend: Backend) -> None:
        g = self.state.generation
        t0 = time.perf_counter()
        tasks, ids = self.planner.generation(self.state, g)
        self._note_training_mixtures(g)
        t1 = time.perf_counter()
        results = map_tasks(backend, tasks)
        t2 = time.perf_counter()
        shares: dict[str, list[int]] = {}
        owners = list(self.state.learners)      # the first tasks are the learners', in order
        for i, (task, result) in enumerate(zip(tasks, results, strict=True)):
            self.results.apply(task, result, f"g{g:04d}", g, ids)
            if task.learn:
                shares[owners[i].name] = self.results.learned(owners[i], result)
        self.state.generation = g + 1
        take_snapshots(self.state, self.cfg, g + 1, shares, self.store)
        if g + 1 >= self.cfg.league.generations:
            self.state.stage = FINAL_PHASE
        self._time(plan=t1 - t0, tasks=t2 - t1, apply=time.perf_counter() - t2)

    def _time(self, **seconds: float) -> None:
        for phase, s in seconds.items():
            self.phase_seconds[phase] += s

    def _note_training_mixtures(self, g: int) -> None:
        """state.json's ``training_mixtures``: for each psro learner, the distribution over the
        other population it trains against in generation ``g`` (the report sets each new
        snapshot against it).  Other meta-strategies leave the state as it was."""
        for learner in self.state.learners:
            meta = self.cfg.matchmaking_of(learner.name).meta_strategy
            _, pool = self.planner.candidates(learner, self.state)
            mix = training_mixture(meta, self.state.entries, self.state.payoff,
                                   learner.population, pool)
            if mix is not None:
                self.state.training_mixtures.setdefault(learner.name, []).append(
                    {"generation": g, "mixture": mix})

    def _closing(self, backend: Backend) -> None:
        """After the last generation: evaluate the pairs the last snapshots made, then, with
        ``refine_trials``, the Nash support's pairs, a round at a time."""
        ids: MatchIds = {}
        t0 = time.perf_counter()
        state = self.state
        done = state.closing_rounds
        phase = FINAL_PHASE if not done else f"{FINAL_PHASE}-{done + 1}"
        tasks: list[Task] = self.planner.evaluations(self.state, phase, 0, ids)
        t1 = time.perf_counter()
        results = map_tasks(backend, tasks)
        t2 = time.perf_counter()
        for task, result in zip(tasks, results, strict=True):
            self.results.apply(task, result, phase, state.generation, ids)
        # refinement rounds go on while the Nash support has pairs short of refine_trials
        state.closing_rounds = done + 1
        state.pending = refinement_pairs(state.entries, state.payoff,
                                         self.cfg.league.refine_trials)
        if not state.pending or state.closing_rounds >= MAX_CLOSING_ROUNDS:
            state.stage = "done"
        self._time(plan=t1 - t0, tasks=t2 - t1, apply=time.perf_counter() - t2)
