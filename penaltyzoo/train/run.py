"""A training run: a keeper through a config's phases, then a greedy evaluation.

Everything lives in one folder per run::

    RUN_DIR/config.toml       the resolved config
    RUN_DIR/state.json        progress: the commit point of every checkpoint
    RUN_DIR/checkpoints/      keeper-<trial>.ckpt, kicker-<trial>.ckpt
    RUN_DIR/records/          the trial records (records.RecordWriter)
    RUN_DIR/summary.json      written when the run ends

Each trial's env seed depends only on the run's seed and the trial's index, so a run that is
interrupted (Ctrl-C, SIGTERM, or killed outright) and started again continues from its last
checkpoint: the trials after it are dropped from the records and played again, and the records
hold every trial exactly once.
"""

from __future__ import annotations

import json
import math
import os
import signal
import time
from collections import deque
from pathlib import Path
from typing import Any

from penaltyzoo.core.provenance import provenance
from penaltyzoo.core.seeds import derive_seed, trial_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.play.agent import Agent, build_agent
from penaltyzoo.play.match import Match, full_record
from penaltyzoo.play.records import RecordWriter, read_records, truncate_records
from penaltyzoo.train.config import Config, config_to_dict, dump_toml
from penaltyzoo.train.curriculum import PhaseProgress, Promoter

STATE_VERSION = 1
EVAL_PHASE = "eval"


def default_run_dir(cfg: Config, seed: int, root: str | Path = "runs") -> Path:
    return Path(root) / f"{cfg.name}-seed{seed}"


class RunExists(RuntimeError):
    pass


class _StopFlag:
    """SIGINT/SIGTERM ask the loop to stop at the next trial boundary; a second SIGINT stops now."""

    def __init__(self) -> None:
        self.requested = False
        self._old: dict[int, Any] = {}

    def __enter__(self) -> _StopFlag:
        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                self._old[sig] = signal.signal(sig, self._handle)
            except ValueError:      # not the main thread: no handlers, Ctrl-C behaves as usual
                pass
        return self

    def _handle(self, signum, frame) -> None:
        if self.requested and signum == signal.SIGINT:
            raise KeyboardInterrupt
        self.requested = True

    def __exit__(self, *exc: Any) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)


def read_state(path: Path, version: int, kind: str | None = None) -> dict[str, Any]:
    """The state.json of an interrupted run (or league), or RunExists saying what is wrong."""
    try:
        state = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as err:
        raise RunExists(f"{path} is corrupt ({err})") from None
    if state.get("version") != version or (kind is not None and state.get("kind") != kind):
        raise RunExists(f"{path} is not a{' ' + kind if kind else ''} state of version {version}")
    return state


def _atomic_json(path: Path, data: Any) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, default=_plain), encoding="utf-8")
    os.replace(tmp, path)


def _plain(value: Any) -> Any:
    if hasattr(value, "item"):
        return value.item()
    if isinstance(value, (set, frozenset, tuple, deque)):
        return list(value)
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


class TrainingRun:
    """Train (or resume training) a keeper as ``cfg`` says, in ``run_dir``."""

    def __init__(self, cfg: Config, run_dir: str | Path, seed: int | None = None,
                 progress: bool = True, max_trials: int | None = None, command: str = "",
                 stop_after: int | None = None) -> None:
        self.cfg = cfg
        self.seed = cfg.seed if seed is None else int(seed)
        self.dir = Path(run_dir)
        self.progress_bar = progress
        self.max_trials = max_trials          # cap on every phase's budget (smoke runs)
        self.command = command
        self.stop_after = stop_after          # stop (as if interrupted) after this many trials
        self.ckpt_dir = self.dir / "checkpoints"
        self.state_path = self.dir / "state.json"

    # ------------------------------------------------------------------ set-up and resume
    def _resolved(self) -> dict[str, Any]:
        d = config_to_dict(self.cfg)
        d["seed"] = self.seed
        return d

    def _prepare_dir(self) -> dict[str, Any] | None:
        """A fresh run folder, or the state of the interrupted run in it."""
        cfg_path = self.dir / "config.toml"
        if self.state_path.exists():
            from penaltyzoo.train.config import load_config

            try:
                # through today's schema, so that fields added since the run began take their
                # defaults on both sides of the comparison
                saved = config_to_dict(load_config(cfg_path))
            except (OSError, ValueError) as err:
                raise RunExists(f"{self.dir} holds a run whose config.toml cannot be read "
                                f"({err}); choose another --out") from None
            if _normalise(saved) != _normalise(self._resolved()):
                raise RunExists(
                    f"{self.dir} holds a run of a different config or seed; resume it with "
                    f"`penaltyzoo train {cfg_path}` or choose another --out")
            return read_state(self.state_path, STATE_VERSION)
        if self.dir.exists() and any(self.dir.iterdir()):
            raise RunExists(f"{self.dir} exists and is not a penaltyzoo run folder; "
                            "choose another --out")
        self.ckpt_dir.mkdir(parents=True, exist_ok=True)
        cfg_path.write_text(dump_toml(self._resolved()), encoding="utf-8")
        return None

    # ------------------------------------------------------------------ the run
    def run(self) -> dict[str, Any]:
        cfg = self.cfg
        state = self._prepare_dir()
        if state is not None and state["stage"] == "done":
            return json.loads((self.dir / "summary.json").read_text(encoding="utf-8"))
        self.env = raw_env(**cfg.env)
        self.keeper = build_agent(cfg.keeper.spec, "keeper", self.env,
                                  derive_seed(self.seed, "keeper"), **cfg.keeper.args)
        resumed = state is not None
        if state is None:
            state = {"version": STATE_VERSION, "trial": 0, "phase_index": 0,
                     "phases": [], "stage": "train", "eval_trials": 0, "wall_seconds": 0.0,
                     "keeper_ckpt": None, "kicker_ckpt": None, "interruptions": 0}
        else:
            self._restore(state)
        self.state = state
        self.writer = RecordWriter(self.dir, cfg.run.flush_every)
        self._t0 = time.perf_counter()
        self._since_start = 0
        try:
            with _StopFlag() as stop:
                self.stop = stop
                if state["stage"] == "train" and not self._train():
                    return self._interrupted()
                if state["stage"] == "eval" and not self._evaluate():
                    return self._interrupted()
        finally:
            self.writer.close()
        return self._finish(resumed)

    def _restore(self, state: dict[str, Any]) -> None:
        """Load the last checkpoint and drop the records played after it."""
        state["interruptions"] = state.get("interruptions", 0) + 1
        truncate_records(self.dir, state["trial"])
        if state["keeper_ckpt"]:
            self.keeper.load(self.ckpt_dir / state["keeper_ckpt"])

    def _kicker_for(self, stage: str, index: int) -> tuple[Agent, str]:
        spec = self.cfg.eval_kicker() if stage == "eval" else self.cfg.phases[index].kicker
        args = dict(spec.args)
        probe = self.state.get("probes", {}).get(str(index)) if stage == "train" else None
        if probe is not None:
            args["side"] = probe["weak_side"]
        kicker = build_agent(spec.spec, "kicker", self.env,
                             derive_seed(self.seed, stage, index), **args)
        ckpt = self.state.get("kicker_ckpt")
        if ckpt and self.state.get("kicker_stage") == [stage, index]:
            kicker.load(self.ckpt_dir / ckpt)
        return kicker, spec.spec

    def _train(self) -> bool:
        cfg, state = self.cfg, self.state
        self.keeper.train(True)
        while state["phase_index"] < len(cfg.phases):
            i = state["phase_index"]
            phase = cfg.phases[i]
            if len(state["phases"]) <= i:
                if i > 0:
                    prev = cfg.phases[i - 1].carry
                    self.keeper.new_phase(prev.replay, prev.exploration)
                state["phases"].append(PhaseProgress(phase.name).as_dict())
            if phase.remedy == "weak_side" and str(i) not in state.setdefault("probes", {}):
                if not self._probe(i):
                    return False
            promoter = Promoter(phase, PhaseProgress.from_dict(state["phases"][i]))
            kicker, _ = self._kicker_for("train", i)
            match = Match(self.env, self.keeper, kicker)
            budget = phase.max_trials if self.max_trials is None else min(
                phase.max_trials, self.max_trials)
            promoter.phase = phase.model_copy(update={"max_trials": budget})
            bar = self._bar(f"{phase.name} ({i + 1}/{len(cfg.phases)})", budget,
                            promoter.progress.trials)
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
                    self._tick(bar, promoter.progress, recent)
                    if state["trial"] % cfg.run.checkpoint_every == 0:
                        state["phases"][i] = promoter.progress.as_dict()
                        self._checkpoint(kicker, "train", i)
            finally:
                if bar is not None:
                    bar.close()
            state["phases"][i] = promoter.progress.as_dict()
            if promoter.progress.failed:
                # an honest end: the later phases are never reached
                state["failed_phase"] = phase.name
                break
            state["phase_index"] = i + 1
            state["kicker_ckpt"] = None
            self._checkpoint(None, "train", i + 1)
        state["stage"] = "eval"
        state["kicker_ckpt"] = None
        self._checkpoint(None, "eval", 0)
        return True

    def _probe(self, i: int) -> bool:
        """The weak-side remedy's measurement: greedy trials against the previous phase's
        kicker, recorded as phase '<name>:probe'; False if interrupted (it reruns on resume)."""
        from penaltyzoo.analysis.tables import side_bias

        phase, state = self.cfg.phases[i], self.state
        start = state["trial"]
        kicker, _ = self._kicker_for("train", i - 1)
        match = Match(self.env, self.keeper, kicker)
        self.keeper.train(False)
        rows = []
        for _ in range(phase.probe_trials):
            if self._should_stop():
                self._rewind(start)
                return False
            record = self._play(match, f"{phase.name}:probe", kicker, learn=False)
            rows.append(record)
        self.keeper.train(True)
        from penaltyzoo.play.records import to_frame

        bias = side_bias(to_frame(rows)).iloc[0]
        weak = bias["weak_side"]
        if weak not in ("left", "right"):     # not significant: the lower save rate still
            weak = "left" if bias["save_rate_left"] < bias["save_rate_right"] else "right"
        state["probes"][str(i)] = {
            "weak_side": weak, "significant": bias["weak_side"] in ("left", "right"),
            "verdict": bias["verdict"], "save_rate_left": float(bias["save_rate_left"]),
            "save_rate_right": float(bias["save_rate_right"]), "p_value": float(bias["p_value"]),
            "trials": phase.probe_trials}
        return True

    def _rewind(self, trial: int) -> None:
        """Forget trials played since ``trial`` (an interrupted probe is played again)."""
        self.writer.close()
        truncate_records(self.dir, trial)
        self.state["trial"] = trial
        self.writer = RecordWriter(self.dir, self.cfg.run.flush_every)

    def _evaluate(self) -> bool:
        state, n = self.state, self.cfg.evaluation.trials
        self.keeper.train(False)
        kicker, _ = self._kicker_for("eval", 0)
        match = Match(self.env, self.keeper, kicker)
        bar = self._bar("evaluation", n, state["eval_trials"])
        recent: deque = deque(maxlen=100)
        try:
            while state["eval_trials"] < n:
                if self._should_stop():
                    self._checkpoint(kicker, "eval", 0)
                    return False
                record = self._play(match, EVAL_PHASE, kicker, learn=False)
                state["eval_trials"] += 1
                recent.append(record["outcome"] == "save")
                if bar is not None:
                    bar.update(1)
                    bar.set_postfix(save100=f"{sum(recent) / len(recent):.2f}")
                if state["eval_trials"] % self.cfg.run.checkpoint_every == 0:
                    self._checkpoint(kicker, "eval", 0)
        finally:
            if bar is not None:
                bar.close()
        state["stage"] = "done"
        return True

    def _should_stop(self) -> bool:
        return self.stop.requested or (
            self.stop_after is not None and self._since_start >= self.stop_after)

    def _play(self, match: Match, phase: str, kicker: Agent, learn: bool) -> dict[str, Any]:
        trial = self.state["trial"]
        seed = trial_seed(self.seed, trial)
        record = match.play(seed, learn=learn, learn_kicker=False)
        self.writer.append(full_record(record, run=self.dir.name, phase=phase, trial=trial,
                                       seed=seed, keeper=self.keeper.name, kicker=kicker.name))
        self.state["trial"] = trial + 1
        self._since_start += 1
        return record

    def _checkpoint(self, kicker: Agent | None, stage: str, index: int) -> None:
        """Agents first, under names of their own; state.json last, as the commit point."""
        state = self.state
        trial = state["trial"]
        keeper_name = f"keeper-{trial:08d}.ckpt"
        self.keeper.save(self.ckpt_dir / keeper_name)
        state["keeper_ckpt"] = keeper_name
        if kicker is not None:
            kicker_name = f"kicker-{trial:08d}.ckpt"
            kicker.save(self.ckpt_dir / kicker_name)
            state["kicker_ckpt"] = kicker_name
            state["kicker_stage"] = [stage, index]
        state["wall_seconds"] = state.get("wall_seconds", 0.0) + self._lap()
        _atomic_json(self.state_path, state)
        keep = {state["keeper_ckpt"], state.get("kicker_ckpt")}
        for path in self.ckpt_dir.glob("*.ckpt"):
            if path.name not in keep:
                path.unlink(missing_ok=True)

    def _lap(self) -> float:
        now = time.perf_counter()
        lap, self._t0 = now - self._t0, now
        return lap

    # ------------------------------------------------------------------ progress
    def _bar(self, desc: str, total: int, initial: int):
        if not self.progress_bar:
            return None
        from tqdm.auto import tqdm

        return tqdm(total=total, initial=initial, desc=desc, unit="trial", dynamic_ncols=True,
                    leave=True)

    def _tick(self, bar, progress: PhaseProgress, recent: deque) -> None:
        if bar is None:
            return
        bar.update(1)
        stats = getattr(self.keeper, "stats", None)
        post = {"streak": progress.streak, "save100": f"{sum(recent) / len(recent):.2f}"}
        if callable(stats):
            eps = stats().get("epsilon")
            if eps is not None:
                post["eps"] = f"{eps:.3f}"
        bar.set_postfix(post, refresh=False)

    # ------------------------------------------------------------------ the end
    def _interrupted(self) -> dict[str, Any]:
        return {"status": "interrupted", "run_dir": str(self.dir), "trial": self.state["trial"],
                "resume": f"penaltyzoo train {self.dir / 'config.toml'} --out {self.dir}"}

    def _finish(self, resumed: bool) -> dict[str, Any]:
        self.state["wall_seconds"] += self._lap()
        _atomic_json(self.state_path, self.state)
        summary = summarise(self.dir, self.cfg, self.state, self.seed, self.command)
        keeper: dict[str, Any] = {"name": self.keeper.name}
        for key in ("stats", "diagnostics"):
            fn = getattr(self.keeper, key, None)
            if callable(fn):
                keeper[key] = fn()
        summary["keeper"] = keeper
        _atomic_json(self.dir / "summary.json", summary)
        return summary


def _normalise(d: Any) -> Any:
    """Configs compare equal whether they came from TOML (lists) or the model (tuples)."""
    if isinstance(d, dict):
        return {k: _normalise(v) for k, v in d.items()}
    if isinstance(d, (list, tuple)):
        return [_normalise(v) for v in d]
    return d


def summarise(run_dir: Path, cfg: Config, state: dict[str, Any], seed: int,
              command: str = "") -> dict[str, Any]:
    """The run summary: trials per phase, pass or fail, and the final evaluation."""
    from penaltyzoo.analysis.stats import wilson_interval
    from penaltyzoo.analysis.tables import outcome_table, side_bias, side_table

    df = read_records(run_dir)
    ev = df[df["phase"] == EVAL_PHASE]
    phases = []
    for p in state["phases"]:
        phases.append({"name": p["name"], "trials": p["trials"], "passed": p["passed"],
                       "failed": p["failed"], "trials_to_criterion": p["trials_to_criterion"],
                       "best_streak": p["best_streak"]})
    saves = int((ev["outcome"] == "save").sum())
    non_goals = int((ev["outcome"] != "goal").sum())
    n = len(ev)
    low, high = wilson_interval(saves, n) if n else (math.nan, math.nan)
    nlow, nhigh = wilson_interval(non_goals, n) if n else (math.nan, math.nan)
    evaluation: dict[str, Any] = {
        "trials": n, "kicker": cfg.eval_kicker().spec, "kicker_args": cfg.eval_kicker().args,
        "save_rate": saves / n if n else math.nan, "save_rate_ci95": [low, high],
        "non_goal_rate": non_goals / n if n else math.nan, "non_goal_rate_ci95": [nlow, nhigh],
    }
    if n:
        evaluation["outcomes"] = {r["outcome"]: int(r["count"])
                                  for r in outcome_table(ev).to_dict("records")}
        evaluation["sides"] = side_table(ev).to_dict("records")
        bias = side_bias(ev).to_dict("records")
        evaluation["side_bias"] = bias[0] if bias else {}
    train_trials = int((df["phase"] != EVAL_PHASE).sum())
    return {
        "config": cfg.name, "seed": seed, "run_dir": str(run_dir),
        "status": "failed" if state.get("failed_phase") else "passed",
        "failed_phase": state.get("failed_phase"),
        "phases": phases, "train_trials": train_trials, "evaluation": evaluation,
        "probes": state.get("probes"),
        "wall_seconds": state.get("wall_seconds"), "interruptions": state.get("interruptions", 0),
        "preset": raw_env(**cfg.env).preset.as_dict(),
        "provenance": provenance(command, seed),
    }
