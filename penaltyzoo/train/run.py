"""A training run: a keeper through a config's phases, then a greedy evaluation.

Everything lives in one folder per run (:mod:`penaltyzoo.train.run_folder`)::

    RUN_DIR/config.toml       the resolved config
    RUN_DIR/state.json        progress: the commit point of every checkpoint
    RUN_DIR/checkpoints/      keeper-<trial>.ckpt, kicker-<trial>.ckpt
    RUN_DIR/records/          the trial records (records.RecordWriter)
    RUN_DIR/summary.json      written when the run ends (:mod:`penaltyzoo.train.summary`)

Each trial's env seed depends only on the run's seed and the trial's index, so a run that is
interrupted (Ctrl-C, SIGTERM, or killed outright) and started again continues from its last
checkpoint: the trials after it are dropped from the records and played again, and the records
hold every trial exactly once.  A phase with a ``remedy`` runs its hook
(:mod:`penaltyzoo.train.hooks`) before its first trial; the run only plays the probe trials the
hook asks for and builds the phase's kicker with the arguments the hook's record gives.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from penaltyzoo.core.seeds import derive_seed, trial_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.play.agent import Agent, build_agent
from penaltyzoo.play.match import Match, full_record
from penaltyzoo.play.records import RecordWriter, truncate_records
from penaltyzoo.train.agent_checkpoint import save_agent
from penaltyzoo.train.batched import BatchedTrials, check_batched_keeper, watched
from penaltyzoo.train.config import Config, Phase, check_kickers, config_to_dict, load_config
from penaltyzoo.train.curriculum import PhaseProgress, Promoter
from penaltyzoo.train.hooks import phase_hook
from penaltyzoo.train.progress import progress_bar, tick
from penaltyzoo.train.run_folder import RunExists, RunFolder, StopFlag, checkpoint_name
from penaltyzoo.train.state import STATE_VERSION, TrainingState, new_state
from penaltyzoo.train.state_checks import check_training_state
from penaltyzoo.train.summary import EVAL_PHASE, keeper_summary, summarise
from penaltyzoo.train.tensorboard import Board, TrialCurves

__all__ = ["EVAL_PHASE", "STATE_VERSION", "RunExists", "TrainingRun", "default_run_dir",
           "new_state"]


def default_run_dir(cfg: Config, seed: int, root: str | Path = "runs") -> Path:
    return Path(root) / f"{cfg.name}-seed{seed}"


def _saved_config(path: Path) -> dict[str, Any]:
    return config_to_dict(load_config(path))


class TrainingRun:
    """Train (or resume training) a keeper as ``cfg`` says, in ``run_dir``."""

    def __init__(self, cfg: Config, run_dir: str | Path, seed: int | None = None,
                 progress: bool = True, max_trials: int | None = None, command: str = "",
                 stop_after: int | None = None, tensorboard: bool = True) -> None:
        self.cfg = cfg
        self.seed = cfg.seed if seed is None else int(seed)
        self.dir = Path(run_dir)
        self.progress_bar = progress
        self.max_trials = max_trials          # cap on every phase's budget (smoke runs)
        self.command = command
        self.stop_after = stop_after          # stop (as if interrupted) after this many trials
        self.tensorboard = tensorboard and cfg.run.tensorboard    # curves (train/tensorboard.py)
        self.folder = RunFolder(self.dir, "run", "train", STATE_VERSION, schema=TrainingState)

    def _resolved(self) -> dict[str, Any]:
        d = config_to_dict(self.cfg)
        d["seed"] = self.seed
        return d

    # ------------------------------------------------------------------ the run
    def run(self) -> dict[str, Any]:
        cfg = self.cfg
        # every agent is built once before the folder is touched: a bad spec or argument
        # writes nothing
        self.env = raw_env(**cfg.env)
        self.keeper = build_agent(cfg.keeper.spec, "keeper", self.env,
                                  derive_seed(self.seed, "keeper"), **cfg.keeper.args)
        check_kickers(cfg, self.env)
        sizes = {True: cfg.envs, False: cfg.eval_envs}        # training, evaluation
        built = {n: BatchedTrials(cfg.env, n, self.seed) for n in set(sizes.values()) if n > 1}
        self.batched = {learn: built.get(n) for learn, n in sizes.items()}
        if any(self.batched.values()):
            check_batched_keeper(self.keeper, cfg.keeper.spec)
        state = self.folder.open(self._resolved(), _saved_config, new_state(self.max_trials))
        try:
            if self.folder.resumed:
                check_training_state(self.folder, state, cfg)   # the folder is untrusted
            self._settings(state)
            if state["stage"] == "done":
                return self._finished(state)
            return self._run(state)
        finally:
            self.folder.close()

    def _settings(self, state: dict[str, Any]) -> None:
        """The command-line settings the run started with are kept: a resume without them
        takes them, a resume with others is refused by name."""
        saved = state.get("settings")
        if saved is None:                       # a state from before settings were kept
            return
        if self.max_trials is None or state["stage"] == "done":
            # a finished run reads back as it ended (the CLI says so; --resume reopens it)
            self.max_trials = saved.get("max_trials")
        elif saved.get("max_trials") != self.max_trials:
            was = saved.get("max_trials")
            flag = "without --max-trials" if was is None else f"with --max-trials {was}"
            raise RunExists(
                f"{self.dir} holds a run that was started {flag}; --max-trials "
                f"{self.max_trials} would change it: resume it with "
                f"`{self._resume_command(was)}`, or choose another --out to train with "
                f"--max-trials {self.max_trials}")
        self.folder.resume_flags = self._flags(self.max_trials)

    @staticmethod
    def _flags(max_trials: int | None) -> str:
        return "" if max_trials is None else f"--max-trials {max_trials}"

    def _resume_command(self, max_trials: int | None) -> str:
        self.folder.resume_flags = self._flags(max_trials)
        return self.folder.resume_command

    def _finished(self, state: dict[str, Any]) -> dict[str, Any]:
        """A finished run's summary; written again from the folder if the run ended before
        it was (its records are complete)."""
        if self.folder.has_summary():
            return self.folder.read_summary()
        self.state = state
        if state["keeper_ckpt"]:
            self._load_keeper(state)
        self.keeper.train(False)
        return self._write_summary()

    def _run(self, state: dict[str, Any]) -> dict[str, Any]:
        if state["stage"] == "created":
            state["stage"] = "train"
        if self.folder.resumed:
            self._restore(state)
        self.state = state
        self.writer = RecordWriter(self.dir, self.cfg.run.flush_every)
        self.board = Board(self.dir, self.tensorboard,
                           state["trial"] if self.folder.resumed else None)
        self._t0 = time.perf_counter()
        self._since_start = 0
        try:
            with StopFlag(self.stop_after) as stop:
                self.stop = stop
                if state["stage"] == "train" and not self._train():
                    return self._interrupted()
                if state["stage"] == "eval" and not self._evaluate():
                    return self._interrupted()
        except KeyboardInterrupt:               # a second Ctrl-C: the last checkpoint stands
            return self._interrupted()
        finally:
            self.writer.close()
            self.board.close()
        return self._finish()

    def _restore(self, state: dict[str, Any]) -> None:
        """Load the last checkpoint and drop the records played after it."""
        state["interruptions"] = state.get("interruptions", 0) + 1
        truncate_records(self.dir, state["trial"])
        if state["keeper_ckpt"]:
            self._load_keeper(state)

    def _load_keeper(self, state: dict[str, Any]) -> None:
        """The keeper from its last checkpoint, that and its side files checked first."""
        for name in state.get("keeper_files", []):
            self.folder.verified_checkpoint(state, name)
        self.keeper.load(self.folder.verified_checkpoint(state, state["keeper_ckpt"]))

    def _kicker_for(self, stage: str, index: int) -> Agent:
        """The kicker of phase ``index`` (its hook's arguments on top) or of the evaluation,
        restored from its checkpoint if the run stopped while it played."""
        spec = self.cfg.eval_kicker() if stage == "eval" else self.cfg.phases[index].kicker
        args = dict(spec.args)
        record = self.state.get("probes", {}).get(str(index)) if stage == "train" else None
        if record is not None:
            args.update(phase_hook(self.cfg.phases[index].remedy).kicker_args(record))
        kicker = build_agent(spec.spec, "kicker", self.env,
                             derive_seed(self.seed, stage, index), **args)
        ckpt = self.state.get("kicker_ckpt")
        if ckpt and self.state.get("kicker_stage") == [stage, index]:
            kicker.load(self.folder.verified_checkpoint(self.state, ckpt))
        return kicker

    # ------------------------------------------------------------------ training
    def _train(self) -> bool:
        """Every phase in turn, to the end or to the first failed one; False if stopped."""
        cfg, state = self.cfg, self.state
        self.keeper.train(True)
        while state["phase_index"] < len(cfg.phases):
            i = state["phase_index"]
            if not self._begin_phase(i) or not self._train_phase(i):
                return False
            if state["phases"][i]["failed"]:
                # an honest end: the later phases are never reached
                state["failed_phase"] = cfg.phases[i].name
                break
            state["phase_index"] = i + 1
            state["kicker_ckpt"] = None
            self._checkpoint(None, "train", i + 1)
        state["stage"] = "eval"
        state["kicker_ckpt"] = None
        self._checkpoint(None, "eval", 0)
        return True

    def _begin_phase(self, i: int) -> bool:
        """Carry the keeper over from the phase before and run the phase's hook, once (its
        record is kept in the state); False if stopped during the hook."""
        phase, state = self.cfg.phases[i], self.state
        if len(state["phases"]) <= i:
            if i > 0:
                prev = self.cfg.phases[i - 1].carry
                self.keeper.new_phase(prev.replay, prev.exploration)
            state["phases"].append(PhaseProgress(phase.name).as_dict())
        hook = phase_hook(phase.remedy)
        if hook is None or str(i) in state.setdefault("probes", {}):
            return True
        record = hook.before_phase(
            i, phase, lambda trials, against: self._probe(phase, trials, against))
        if record is None:
            return False
        state["probes"][str(i)] = record
        return True

    def _probe(self, phase: Phase, trials: int, against: int) -> list[dict[str, Any]] | None:
        """Greedy trials against phase ``against``'s kicker, recorded as phase
        '<name>:probe'; None if stopped (they are forgotten and played again on resume)."""
        start = self.state["trial"]
        kicker = self._kicker_for("train", against)
        match = Match(self.env, self.keeper, kicker)
        self.keeper.train(False)
        rows = []
        for _ in range(trials):
            if self._should_stop():
                self._rewind(start)
                return None
            rows.append(self._play(match, f"{phase.name}:probe", kicker, learn=False))
        self.keeper.train(True)
        return rows

    def _train_phase(self, i: int) -> bool:
        """Phase ``i``'s trials until its promotion rule or budget ends it; False if stopped."""
        cfg, state = self.cfg, self.state
        phase = cfg.phases[i]
        promoter = Promoter(phase, PhaseProgress.from_dict(state["phases"][i]))
        kicker = self._kicker_for("train", i)
        self.board.scalar("phase/index", i, state["trial"])
        budget = phase.max_trials if self.max_trials is None else min(
            phase.max_trials, self.max_trials)
        match = self._match(kicker, "trial", 100, True, budget - promoter.progress.trials, 0)
        promoter.phase = phase.model_copy(update={"max_trials": budget})
        bar = progress_bar(self.progress_bar, f"{phase.name} ({i + 1}/{len(cfg.phases)})",
                           budget, promoter.progress.trials)
        recent: deque = deque(maxlen=100)
        try:
            while not promoter.done:
                if self._should_stop():
                    state["phases"][i] = promoter.progress.as_dict()
                    self._checkpoint(kicker, "train", i)
                    return False
                record = self._play(match, phase.name, kicker, learn=True)
                promoter.update(record["outcome"])
                recent.append(record["outcome"] == "save")
                tick(bar, recent, promoter.progress.streak, getattr(self.keeper, "stats", None))
                if state["trial"] % cfg.run.checkpoint_every == 0:
                    state["phases"][i] = promoter.progress.as_dict()
                    self._checkpoint(kicker, "train", i)
        finally:
            if bar is not None:
                bar.close()
        state["phases"][i] = promoter.progress.as_dict()
        self.board.scalar("phase/promoted", 0 if state["phases"][i]["failed"] else 1,
                          state["trial"])
        return True

    def _match(self, kicker: Agent, curves: str, window: int, learn: bool, left: int,
               done: int) -> Match | Iterator[tuple[int, dict[str, Any]]]:
        """The keeper against ``kicker``, each trial's curves on the board under ``curves``;
        with ``[train] envs`` the next ``left`` trials' ``(seed, record)``, N at a time
        (:mod:`penaltyzoo.train.batched`) in chunks ending at the checkpoints (``done``
        trials of this stage played), the keeper learning if ``learn``."""
        hook = TrialCurves(self.board, lambda: self.state["trial"], self.keeper, curves, window)
        games = self.batched[learn]
        if games is None:
            return Match(self.env, self.keeper, kicker, hooks=[hook])
        start = self.state["trial"]
        return watched(games.play(self.keeper, kicker, start, start + left,
                                  self.cfg.run.checkpoint_every, start - done, learn), hook)

    def _rewind(self, trial: int) -> None:
        """Forget trials played since ``trial`` (an interrupted probe is played again)."""
        self.writer.close()
        truncate_records(self.dir, trial)
        self.state["trial"] = trial
        self.writer = RecordWriter(self.dir, self.cfg.run.flush_every)

    # ------------------------------------------------------------------ evaluation
    def _evaluate(self) -> bool:
        state, n = self.state, self.cfg.evaluation.trials
        self.keeper.train(False)
        kicker = self._kicker_for("eval", 0)
        match = self._match(kicker, "eval", max(n, 1), False, n - state["eval_trials"],
                            state["eval_trials"])
        bar = progress_bar(self.progress_bar, "evaluation", n, state["eval_trials"])
        recent: deque = deque(maxlen=100)
        try:
            while state["eval_trials"] < n:
                if self._should_stop():
                    self._checkpoint(kicker, "eval", 0)
                    return False
                record = self._play(match, EVAL_PHASE, kicker, learn=False)
                state["eval_trials"] += 1
                recent.append(record["outcome"] == "save")
                tick(bar, recent)
                if state["eval_trials"] % self.cfg.run.checkpoint_every == 0:
                    self._checkpoint(kicker, "eval", 0)
        finally:
            if bar is not None:
                bar.close()
        state["stage"] = "done"
        return True

    # ------------------------------------------------------------------ trials and checkpoints
    def _should_stop(self) -> bool:
        return self.stop.due(self._since_start)

    def _play(self, match: Match | Iterator[tuple[int, dict[str, Any]]], phase: str,
              kicker: Agent, learn: bool) -> dict[str, Any]:
        """The next trial (played now, or the batched games' next), into the records."""
        trial = self.state["trial"]
        if isinstance(match, Match):
            seed = trial_seed(self.seed, trial)
            record = match.play(seed, learn=learn, learn_kicker=False)
        else:
            seed, record = next(match)
        self.writer.append(full_record(record, run=self.dir.name, phase=phase, trial=trial,
                                       seed=seed, keeper=self.keeper.name, kicker=kicker.name))
        self.state["trial"] = trial + 1
        self._since_start += 1
        return record

    def _checkpoint(self, kicker: Agent | None, stage: str, index: int) -> None:
        """Agents first, under names of their own; state.json last, as the commit point."""
        state = self.state
        trial = state["trial"]
        keeper_name = checkpoint_name("keeper", trial)
        side_files = save_agent(self.keeper, self.folder.checkpoint(keeper_name))
        state["keeper_ckpt"] = keeper_name
        state["keeper_files"] = sorted(side_files)
        if kicker is not None:
            kicker_name = checkpoint_name("kicker", trial)
            kicker.save(self.folder.checkpoint(kicker_name))
            state["kicker_ckpt"] = kicker_name
            state["kicker_stage"] = [stage, index]
        sums = state.get("checksums", {})
        state["checksums"] = {n: sums[n] for n in (state.get("kicker_ckpt"),) if n in sums}
        self.folder.record_checksum(state, keeper_name)
        state["checksums"].update(side_files)
        if kicker is not None:
            self.folder.record_checksum(state, state["kicker_ckpt"])
        state["wall_seconds"] = state.get("wall_seconds", 0.0) + self._lap()
        self.folder.write_state(state)
        self.folder.prune_checkpoints({state["keeper_ckpt"], state.get("kicker_ckpt"),
                                       *state["keeper_files"]})

    def _lap(self) -> float:
        now = time.perf_counter()
        lap, self._t0 = now - self._t0, now
        return lap

    # ------------------------------------------------------------------ the end
    def _interrupted(self) -> dict[str, Any]:
        return {"status": "interrupted", "run_dir": str(self.dir), "trial": self.state["trial"],
                "resume": self.folder.resume_command}

    def _finish(self) -> dict[str, Any]:
        self.state["wall_seconds"] += self._lap()
        self.folder.write_state(self.state)
        return self._write_summary()

    def _write_summary(self) -> dict[str, Any]:
        """summary.json from the folder's records and state, and the keeper as it ended."""
        summary = summarise(self.dir, self.cfg, self.state, self.seed, self.command)
        summary["keeper"] = keeper_summary(self.keeper)
        self.folder.write_summary(summary)
        return summary
