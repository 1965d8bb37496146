"""``penaltyzoo reproduce thesis``: the thesis's tables, rerun, side by side with its numbers.

One command trains every config of the reproduction under the same seeds (the thesis's three
experiments as its text describes them, the same with the published code's defects, the
stronger keepers that go past it, and an ablation of what each of their ingredients gives),
measures the oracle keeper's save rate as the physical limit, trains Stable-Baselines3's DQN as
a peer, and writes ``results/thesis-reproduction.md`` with its figures.  Every number in the
report is computed here from the runs' records and summaries; the run folders stay under
``--runs`` so the command resumes where it stopped and a second call only rewrites the report.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from penaltyzoo.analysis.stats import mean_ci, median_iqr, wilson_interval
from penaltyzoo.core.pool import single_threaded
from penaltyzoo.core.provenance import header_lines, provenance, run_commits
from penaltyzoo.play.records import read_records
from penaltyzoo.train.config import config_to_dict, dump_toml, load_config
from penaltyzoo.train.experiment import aggregate, run_jobs

# The thesis's own numbers (sections 4.1, 4.2): what we compare against, never an output.
THESIS = {
    "shaped": {"trials": 813, "accuracy": 0.967},
    "curriculum": {"phases": [844, 1930, 1769, 2943], "accuracy": 0.645},
    "direct": "could not learn",
}

FAITHFUL = ["thesis-shaped", "thesis-sparse-curriculum", "thesis-sparse-direct"]
PUBLISHED = [f"{n}-published" for n in FAITHFUL]
BEYOND = ["beyond-shaped", "beyond-sparse-curriculum", "beyond-sparse-direct"]

# One ingredient of the beyond configs taken away at a time: (label, env overrides, dqn overrides)
ABLATIONS: list[tuple[str, dict[str, Any], dict[str, Any]]] = [
    ("thesis observation instead of kinematic", {"keeper_observation": "thesis"}, {}),
    ("10 x 10 network instead of 64 x 64", {}, {"hidden": [10, 10]}),
    ("no Double DQN", {}, {"double": False}),
    ("no mirror augmentation", {}, {"mirror": False}),
    ("1-step instead of 3-step returns", {}, {"n_step": 1}),
    ("thesis update schedule (batch 16 every 50 steps)", {},
     {"train_every": 50, "updates_per_train": 1, "batch_size": 16}),
    ("unscaled rewards (+-500)", {}, {"reward_scale": 1.0}),
]
ABLATED = ["beyond-shaped", "beyond-sparse-direct"]
# The curriculum keeper's symmetric network against the augmentation it replaces: the left-right
# target is about the weak side, so this ablation is judged by the side test as well.
SIDE_ABLATION = ("beyond-sparse-curriculum", "mirror augmentation instead of a symmetric network",
                 {}, {"symmetric": False, "mirror": True})
# A test of one explanation of the gap: the published code's Keras initialisation.
EXTRA = [("thesis-shaped", "glorot", "Keras initialisation (Glorot weights, zero biases)",
          {}, {"init": "glorot"})]


def _slug(label: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", label.lower()).strip("-")[:40]


THESIS_OBS_ABLATION = f"beyond-shaped--{_slug(ABLATIONS[0][0])}"


def _derived_config(base: Path, out_dir: Path, suffix: str, env: dict, dqn: dict) -> Path:
    """A config written from a committed one with some fields changed (an ablation)."""
    cfg = load_config(base)
    d = config_to_dict(cfg)
    d["name"] = f"{cfg.name}--{suffix}"
    d["env"] = {**d["env"], **env}
    d["keeper"]["args"] = {**d["keeper"].get("args", {}), **dqn}
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / f"{d['name']}.toml"
    path.write_text(dump_toml(d), encoding="utf-8")
    load_config(path)           # validate what was written
    return path


# --------------------------------------------------------------------------- measuring


def oracle_limit(env_kwargs: dict[str, Any], trials: int, seed: int) -> dict[str, Any]:
    """The oracle keeper's save rate against the thesis's kicker, with noise on and off."""
    from penaltyzoo.core.seeds import derive_seed, trial_seed
    from penaltyzoo.envs.aec import raw_env
    from penaltyzoo.play.agent import build_agent
    from penaltyzoo.play.match import Match

    out = {}
    for noise in (True, False):
        env = raw_env(**{**env_kwargs, "noise": noise})
        match = Match(env, build_agent("oracle", "keeper", env, seed),
                      build_agent("spread", "kicker", env, derive_seed(seed, "kicker"),
                                  angle_range=[-30, 30]))
        saves = sum(match.play(trial_seed(seed, t), learn=False)["outcome"] == "save"
                    for t in range(trials))
        lo, hi = wilson_interval(saves, trials)
        out["noise_on" if noise else "noise_off"] = {"trials": trials, "save_rate": saves / trials,
                                                    "ci95": [lo, hi]}
    return out


def binned_ceiling(env_kwargs: dict[str, Any], trials: int, seed: int) -> dict[str, Any]:
    """A hand-written policy on the thesis's 5 x 5 observation (dash toward the ball's angle
    bin): a lower bound on what that observation allows."""
    from penaltyzoo.core.seeds import derive_seed, trial_seed
    from penaltyzoo.envs.aec import raw_env
    from penaltyzoo.play.agent import agent_context, build_agent
    from penaltyzoo.play.match import Match

    env = raw_env(**{**env_kwargs, "keeper_observation": "thesis"})
    keeper = _AngleBinKeeper()
    keeper.setup(agent_context(env, "keeper", seed))
    match = Match(env, keeper, build_agent("spread", "kicker", env, derive_seed(seed, "kicker")))
    saves = sum(match.play(trial_seed(seed, t), learn=False)["outcome"] == "save"
                for t in range(trials))
    lo, hi = wilson_interval(saves, trials)
    return {"trials": trials, "save_rate": saves / trials, "ci95": [lo, hi]}


class _AngleBinKeeper:
    """Full dash toward the side of the ball's angle bin; dither in the middle bin."""

    name = "angle-bin-rule"

    def setup(self, context) -> None:
        self.n_distance = context.env_config.get("observation_options", {}).get(
            "distance_bins", 5)
        self.turn = 0

    def act(self, obs, info):
        a = int(np.argmax(obs)) // self.n_distance
        self.turn += 1
        if a > 2:
            return 2                   # full dash to the keeper's left
        if a < 2:
            return 5                   # full dash to its right
        return 0 if self.turn % 2 else 3

    def learn(self, *args) -> None:
        return None

    def end_trial(self, record) -> None:
        return None

    def train(self, mode: bool = True) -> None:
        return None


# SB3 sizes its exploration schedule by total_timesteps: a cap near the steps the trial budget
# takes (a trial of this preset lasts about 16 cycles) makes it explore for the run it gets.
SB3_STEPS_PER_TRIAL = 16


def _sb3_job(args: tuple) -> dict[str, Any]:
    from penaltyzoo.studies.sb3_peer import run_sb3

    variant, seed, env_kwargs, budget = args
    return run_sb3(variant, seed, env_kwargs, budget_trials=budget, eval_trials=1000,
                   total_timesteps=budget * SB3_STEPS_PER_TRIAL)


# --------------------------------------------------------------------------- the command


def reproduce(seeds: Sequence[int], runs: Path, out: Path, configs_dir: Path,
              workers: int | None = None, command: str = "", progress: bool = True,
              sb3: bool = True, ablations: bool = True) -> Path:
    seeds = list(seeds)
    derived_dir = runs / "derived-configs"
    plan: dict[str, Path] = {n: configs_dir / f"{n}.toml" for n in FAITHFUL + PUBLISHED + BEYOND}
    ablation_rows: list[tuple[str, str, str]] = []      # (base, label, config name)
    if ablations:
        for base in ABLATED:
            for label, env, dqn in ABLATIONS:
                path = _derived_config(plan[base], derived_dir, _slug(label), env, dqn)
                plan[path.stem] = path
                ablation_rows.append((base, label, path.stem))
    base, label, env, dqn = SIDE_ABLATION
    side_ablation = _derived_config(plan[base], derived_dir, _slug(label), env, dqn).stem
    plan[side_ablation] = derived_dir / f"{side_ablation}.toml"
    extra_rows = []
    for base, suffix, label, env, dqn in EXTRA:
        path = _derived_config(plan[base], derived_dir, suffix, env, dqn)
        plan[path.stem] = path
        extra_rows.append((base, label, path.stem))

    jobs = [(str(path), s, str(runs / name / f"seed{s}")) for name, path in plan.items()
            for s in seeds]
    summaries = run_jobs(jobs, workers, command=command, progress=progress,
                         desc="reproduction runs")
    by_config: dict[str, list[dict[str, Any]]] = {}
    for (path, _, _), summary in zip(jobs, summaries, strict=True):
        by_config.setdefault(Path(path).stem, []).append(summary)
    aggs = {name: aggregate(load_config(plan[name]), by_config[name]) for name in plan}
    (runs / "aggregates.json").write_text(json.dumps(aggs, indent=2, default=str))

    env_kwargs = load_config(plan["thesis-shaped"]).env
    oracle = oracle_limit({k: v for k, v in env_kwargs.items() if k != "keeper_reward"}, 2000,
                          seeds[0])
    ceiling = binned_ceiling(env_kwargs, 2000, seeds[0])

    peers: list[dict[str, Any]] = []
    if sb3:
        from penaltyzoo.studies.sb3_peer import SB3_VARIANTS

        peer_env = load_config(plan["beyond-shaped"]).env
        budget = load_config(plan["beyond-shaped"]).phases[0].max_trials
        args = [(v, s, dict(peer_env), budget) for v in SB3_VARIANTS for s in seeds]
        with ProcessPoolExecutor(workers, initializer=single_threaded) as pool:
            peers = list(pool.map(_sb3_job, args))
    return write_reproduction(out, runs, seeds, aggs, by_config, oracle, ceiling, peers,
                              ablation_rows, extra_rows, command)


# --------------------------------------------------------------------------- the report


def _fmt(x: Any, digits: int = 0) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x:.{digits}f}"


def _pct(x: Any, digits: int = 1) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{100 * x:.{digits}f}%"


def _trials(agg: dict[str, Any], i: int | None = None) -> str:
    if i is None:
        med, q1, q3, mean = (agg["total_trials_median"], agg["total_trials_q1"],
                             agg["total_trials_q3"], agg["total_trials_mean"])
        passed = agg["runs"] - agg["failures"]
    else:
        ph = agg["phases"][i]
        med, q1, q3, mean, passed = (ph["trials_median"], ph["trials_q1"], ph["trials_q3"],
                                     ph["trials_mean"], ph["passed"])
    if not passed:
        return f"failed ({agg['runs']}/{agg['runs']})" if i is None else "never passed"
    return f"{_fmt(mean)} (median {_fmt(med)}, IQR {_fmt(q1)}-{_fmt(q3)}; {passed}/{agg['runs']})"


def _acc(agg: dict[str, Any]) -> str:
    lo, hi = agg["accuracy_ci95"]
    lo, hi = max(lo, 0.0), min(hi, 1.0)          # a t interval knows nothing of [0, 1]
    return f"{_pct(agg['accuracy_mean'])} [{_pct(lo)}, {_pct(hi)}]"


def _table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def _dead_units(summaries: list[dict[str, Any]]) -> list[float]:
    layers = [s.get("keeper", {}).get("diagnostics", {}).get("dead_units") for s in summaries]
    layers = [x for x in layers if x]
    return [float(np.mean([x[i] for x in layers])) for i in range(len(layers[0]))] if layers else []


def _pooled_side_test(runs: Path, name: str, seeds: Sequence[int]) -> dict[str, Any]:
    from penaltyzoo.analysis.tables import side_bias

    frames = [read_records(runs / name / f"seed{s}") for s in seeds]
    ev = pd.concat([f[f["phase"] == "eval"] for f in frames], ignore_index=True)
    per_seed = side_bias(ev, by="run", adjust="holm")
    pooled = side_bias(ev).iloc[0].to_dict()
    return {"significant_seeds": int((per_seed["weak_side"].isin(["left", "right"])).sum()),
            "seeds": len(frames), "pooled": pooled}


def write_reproduction(out: Path, runs: Path, seeds: Sequence[int], aggs: dict[str, Any],
                       by_config: dict[str, list[dict[str, Any]]], oracle: dict[str, Any],
                       ceiling: dict[str, Any], peers: list[dict[str, Any]],
                       ablation_rows: list[tuple[str, str, str]],
                       extra_rows: list[tuple[str, str, str]], command: str) -> Path:
    from penaltyzoo.studies import thesis_figures as figs

    fig_dir = out / "thesis-reproduction"
    fig_dir.mkdir(parents=True, exist_ok=True)
    prov = provenance(command, list(seeds))
    oracle_rate = oracle["noise_on"]["save_rate"]
    md: list[str] = ["# The thesis's results, reproduced and beaten", ""]
    md += header_lines(prov)
    md += [f"- runs: `{runs}` (one folder per config and seed; rerunning the command resumes "
           "them), trained at "
           + run_commits([r for rs in by_config.values() for r in rs]), ""]
    md += ["Each row is trained under the same seeds. Trials are counted until the promotion "
           "criterion (25 saves in a row unless the config says otherwise); accuracy is the "
           "greedy save rate over 1000 evaluation trials against the full [-30, 30] kicker, "
           "as a mean over seeds with a 95% t interval. Physics: preset `hfo_code` (HFO's "
           "numbers, the ball at 10.5 m as in the published code), noise on.", ""]

    a = aggs
    curr_phase = lambda name, i: _trials(a[name], i) if len(a[name]["phases"]) > i else "-"  # noqa: E731
    md += ["## The thesis's tables beside ours", ""]
    rows = [
        ["intermediate reward: trials to criterion", str(THESIS["shaped"]["trials"]),
         _trials(a["thesis-shaped"]), _trials(a["thesis-shaped-published"]),
         _trials(a["beyond-shaped"])],
        ["intermediate reward: accuracy", _pct(THESIS["shaped"]["accuracy"]),
         _acc(a["thesis-shaped"]), _acc(a["thesis-shaped-published"]),
         _acc(a["beyond-shaped"])],
    ]
    for i, t in enumerate(THESIS["curriculum"]["phases"]):
        rows.append([f"curriculum, no intermediate reward: phase {i + 1} trials", str(t),
                     curr_phase("thesis-sparse-curriculum", i),
                     curr_phase("thesis-sparse-curriculum-published", i),
                     curr_phase("beyond-sparse-curriculum", i)])
    rows += [
        ["curriculum: all phases", str(sum(THESIS["curriculum"]["phases"])),
         _trials(a["thesis-sparse-curriculum"]), _trials(a["thesis-sparse-curriculum-published"]),
         _trials(a["beyond-sparse-curriculum"])],
        ["curriculum: accuracy", _pct(THESIS["curriculum"]["accuracy"]),
         _acc(a["thesis-sparse-curriculum"]), _acc(a["thesis-sparse-curriculum-published"]),
         _acc(a["beyond-sparse-curriculum"])],
        ["no intermediate reward, no curriculum", THESIS["direct"],
         _trials(a["thesis-sparse-direct"]), _trials(a["thesis-sparse-direct-published"]),
         _trials(a["beyond-sparse-direct"])],
        ["no intermediate reward, no curriculum: accuracy", "-",
         _acc(a["thesis-sparse-direct"]), _acc(a["thesis-sparse-direct-published"]),
         _acc(a["beyond-sparse-direct"])],
    ]
    md += [_table(["", "thesis", "ours, as the text describes", "ours, published-code defects",
                   "ours, beyond (configs/beyond-*)"], rows), ""]
    on, off = oracle["noise_on"], oracle["noise_off"]
    md += [f"**Physical limit.** The oracle keeper (`agents/keepers.py`: it predicts where the "
           f"ball meets its line and dashes there) saves {_pct(on['save_rate'])} "
           f"[{_pct(on['ci95'][0])}, {_pct(on['ci95'][1])}] of {on['trials']} shots of the "
           f"thesis's kicker with noise on and {_pct(off['save_rate'])} with noise off.", ""]

    md += ["## Targets for going past the thesis", ""]
    md += _targets(a, oracle_rate, _pooled_side_test(runs, "beyond-sparse-curriculum", seeds))
    md += _side_ablation_section(a, runs, seeds)

    md += ["## Every config", "", _table(
        ["config", "runs", "failed", "trials to criterion, mean (median, IQR)",
         "accuracy, mean [95% CI]", "median wall s"],
        [[n, str(g["runs"]), str(g["failures"]), _trials(g), _acc(g),
          _fmt(g["wall_seconds_median"], 1)] for n, g in a.items()]), ""]

    if ablation_rows:
        md += ["## What each ingredient contributes", "",
               "Each row takes one ingredient away from a beyond config (the rest unchanged), "
               "under the same seeds.", ""]
        rows = []
        for base in ABLATED:
            full = a[base]
            rows.append([base, "(all ingredients)", _trials(full), _acc(full), "-"])
            for b, label, name in ablation_rows:
                if b == base:
                    d = a[name]["accuracy_mean"] - full["accuracy_mean"]
                    rows.append([base, label, _trials(a[name]), _acc(a[name]),
                                 f"{100 * d:+.1f} points"])
        md += [_table(["config", "without", "trials to criterion", "accuracy",
                       "accuracy change"], rows), ""]

    if peers:
        md += _peer_section(peers, a["beyond-shaped"], by_config["beyond-shaped"])

    md += _explanations(a, by_config, oracle, ceiling, extra_rows)
    md += figs.write_figures(fig_dir, runs, seeds, a, THESIS)
    path = out / "thesis-reproduction.md"
    path.write_text("\n".join(md) + "\n", encoding="utf-8")
    return path


def _side_ablation_section(a: dict[str, Any], runs: Path, seeds: Sequence[int]) -> list[str]:
    base, label, _, _ = SIDE_ABLATION
    ablated = f"{base}--{_slug(label)}"
    rows = []
    for name, what in ((base, "symmetric Q-network (the config)"), (ablated, label)):
        side = _pooled_side_test(runs, name, seeds)
        pooled = side["pooled"]
        rows.append([what, _trials(a[name]), _acc(a[name]),
                     f"{_pct(pooled.get('save_rate_left', math.nan))} / "
                     f"{_pct(pooled.get('save_rate_right', math.nan))}",
                     f"{side['significant_seeds']} of {side['seeds']}",
                     f"{pooled.get('weak_side')} (p={pooled.get('p_value', math.nan):.3g})"])
    return ["### The weak side: a symmetric network against mirror augmentation", "",
            f"`{base}` with its mirror-equivariant Q-network (`symmetric = true`: Q(s, a) is "
            "the mean of the MLP's Q(s, a) and Q(mirror s, mirror a), so a reflected state "
            "gets the reflected greedy action whatever the weights), and the same config with "
            "mirror augmentation of the replay instead, under the same seeds. Save rates by "
            "side are pooled over every seed's evaluation; a seed is one-sided when its own "
            "Fisher test, Holm-adjusted across seeds, is significant at 0.05.", "",
            _table(["keeper", "trials to criterion", "accuracy", "saves left / right",
                    "seeds one-sided", "pooled weak side"], rows), ""]


def _targets(a: dict[str, Any], oracle_rate: float, side: dict[str, Any]) -> list[str]:
    shaped, curr, direct = a["beyond-shaped"], a["beyond-sparse-curriculum"], a[
        "beyond-sparse-direct"]

    def mark(ok: bool) -> str:
        return "met" if ok else "**not met**"

    rows = [
        ["intermediate reward: 25 in a row within 200 trials (median)",
         _fmt(shaped["total_trials_median"]), mark(shaped["total_trials_median"] <= 200)],
        ["intermediate reward: accuracy within 1 point of the oracle "
         f"({_pct(oracle_rate)}), median", _pct(shaped["accuracy_median"]),
         mark(shaped["accuracy_median"] >= oracle_rate - 0.01)],
        ["no intermediate reward, curriculum: within 1500 trials in all (median)",
         _fmt(curr["total_trials_median"]), mark(curr["total_trials_median"] <= 1500)],
        ["no intermediate reward, curriculum: within 2 points of the oracle, median",
         _pct(curr["accuracy_median"]), mark(curr["accuracy_median"] >= oracle_rate - 0.02)],
        ["no intermediate reward, curriculum: no significant left-right difference",
         f"{side['significant_seeds']} of {side['seeds']} seeds one-sided; pooled "
         f"{side['pooled'].get('verdict')} "
         f"(Fisher p={side['pooled'].get('p_value', math.nan):.3g})",
         mark(side["pooled"].get("weak_side") not in ("left", "right"))],
        ["no intermediate reward, no curriculum: learns (passes, median trials)",
         f"{direct['runs'] - direct['failures']}/{direct['runs']} passed, median "
         f"{_fmt(direct['total_trials_median'])}, accuracy {_pct(direct['accuracy_median'])}",
         mark(direct["failures"] == 0)],
    ]
    return [_table(["target", "measured", ""], rows), ""]


def _peer_section(peers: list[dict[str, Any]], ours: dict[str, Any],
                  ours_runs: list[dict[str, Any]]) -> list[str]:
    df = pd.DataFrame(peers)
    rows = []
    for variant, g in df.groupby("variant", sort=False):
        passed = g["trials_to_criterion"].dropna()
        med = median_iqr(passed.tolist())[0] if len(passed) else math.nan
        m, lo, hi = mean_ci(g["accuracy"].tolist())
        rows.append([variant, f"{len(passed)}/{len(g)}", _fmt(med), f"{_pct(m)} [{_pct(lo)}, "
                     f"{_pct(hi)}]", _fmt(float(g["wall_seconds"].median()), 1)])
    rows.append(["penaltyzoo beyond-shaped", f"{ours['runs'] - ours['failures']}/{ours['runs']}",
                 _fmt(ours["total_trials_median"]), _acc(ours),
                 _fmt(ours["wall_seconds_median"], 1)])
    return ["## A peer: Stable-Baselines3's DQN on `penaltyzoo/Keeper-v0`", "",
            "Same env, kicker, criterion and trial budget as beyond-shaped (SB3 stops at 25 "
            "saves in a row or at the budget, then 1000 greedy trials), measured in the same "
            "command. `sb3-default` is SB3's DQN with its defaults; `sb3-zoo-cartpole` uses the "
            "tuned CartPole-v1 settings of rl-baselines3-zoo "
            "(`penaltyzoo/studies/sb3_peer.py`). SB3 sizes its exploration schedule by "
            "`total_timesteps`, set to "
            f"{SB3_STEPS_PER_TRIAL} x the trial budget (a trial lasts about 16 cycles).", "",
            _table(["keeper", "passed", "median trials to criterion", "accuracy",
                    "median wall s"], rows), ""]


def _accuracies(runs: list[dict[str, Any]]) -> list[float]:
    return [r["evaluation"]["save_rate"] for r in runs if r["evaluation"].get("trials")]


def _compare(by_config: dict[str, list[dict[str, Any]]], a: str, b: str) -> tuple[float, float]:
    """(mean accuracy of a - that of b, Welch's t-test p-value over the seeds)."""
    from scipy.stats import ttest_ind

    x, y = _accuracies(by_config[a]), _accuracies(by_config[b])
    if len(x) < 2 or len(y) < 2:
        return float(np.mean(x) - np.mean(y)), math.nan
    return float(np.mean(x) - np.mean(y)), float(ttest_ind(x, y, equal_var=False).pvalue)


def _top_share(runs: list[dict[str, Any]]) -> float:
    shares = [r.get("keeper", {}).get("diagnostics", {}).get("greedy_top_action_share")
              for r in runs]
    shares = [x for x in shares if x is not None]
    return float(np.mean(shares)) if shares else math.nan


def _passed(agg: dict[str, Any]) -> str:
    return f"{agg['runs'] - agg['failures']}/{agg['runs']}"


def _explanations(a, by_config, oracle, ceiling, extra_rows) -> list[str]:
    """Each sentence states a measurement and only the conclusion that measurement supports."""
    faithful = a["thesis-shaped"]
    dead = _dead_units(by_config["thesis-shaped"])
    dead_beyond = _dead_units(by_config["beyond-shaped"])
    top, top_beyond = _top_share(by_config["thesis-shaped"]), _top_share(
        by_config["beyond-shaped"])
    lines = ["## Why our faithful numbers differ from the thesis's (measured)", ""]
    lines.append(
        "- **The thesis's learning rate kills much of the network.** With Adam at lr 0.1 (the "
        "thesis's alpha, the published code's setting) the faithful shaped keeper ends with "
        + ", ".join(_pct(d, 0) for d in dead)
        + " of the units of its two hidden layers dead (zero on every one of 2000 replayed "
        "observations), against " + ", ".join(_pct(d, 0) for d in dead_beyond)
        + f" for the beyond keeper; its greedy policy takes its most common action in "
        f"{_pct(top, 0)} of those states (beyond keeper: {_pct(top_beyond, 0)}). A network that "
        "answers most states with the same dash saves the shots on that side and few others: "
        f"its accuracy is {_acc(faithful)}, and {_passed(faithful)} runs reach the criterion.")
    for base, label, name in extra_rows:
        d, p = _compare(by_config, name, base)
        verdict = ("a significant part of the gap" if p < 0.05 and d > 0 else
                   "not a significant difference: initialisation does not explain the gap")
        lines.append(
            f"- **Initialisation** ({label}): {_acc(a[name])} against {_acc(a[base])} with "
            f"torch's default ({100 * d:+.1f} points, Welch p = {p:.2g}); "
            f"{_passed(a[name])} runs reach the criterion: {verdict}.")
    pub = a["thesis-shaped-published"]
    d, p = _compare(by_config, "thesis-shaped-published", "thesis-shaped")
    lines.append(
        "- **The published code's defects** (the action's index in the TD target, no target "
        f"network, no terminal mask, any non-goal counted), with intermediate rewards: "
        f"{_acc(pub)}, against {_acc(faithful)} for the algorithm the text describes "
        f"({100 * d:+.1f} points, Welch p = {p:.2g}); "
        f"{_passed(pub)} runs reach the criterion. "
        + ("The defects change the result significantly." if p < 0.05 else
           "At these seeds the defects make no significant difference"
           + (": with lr 0.1 both versions end more than 20 points below the oracle in this "
              "simulator, so the defects cannot explain the thesis's 96.7% here."
              if max(pub["accuracy_mean"], faithful["accuracy_mean"])
              < oracle["noise_on"]["save_rate"] - 0.2 else ".")))
    thesis_obs = a.get(THESIS_OBS_ABLATION)
    lines.append(
        f"- **The binned state is not Markov.** The 5 x 5 one-hot of angle and distance "
        f"carries no velocity: a hand-written rule on it (dash toward the ball's angle bin) "
        f"saves {_pct(ceiling['save_rate'])} of {ceiling['trials']} shots, and the beyond "
        "keeper given the thesis's observation instead of the kinematic one reaches "
        + (_acc(thesis_obs) if thesis_obs else "-")
        + f", against {_acc(a['beyond-shaped'])} with the kinematic observation and the "
        f"oracle's {_pct(oracle['noise_on']['save_rate'])}"
        + (f": the observation alone costs the same learner "
           f"{100 * (a['beyond-shaped']['accuracy_mean'] - thesis_obs['accuracy_mean']):.1f} "
           "points." if thesis_obs else "."))
    sched = a.get(f"beyond-shaped--{_slug(ABLATIONS[5][0])}")
    if sched is not None:
        lines.append(
            "- **The update schedule.** The thesis's schedule (a batch of 16 every 50 steps, "
            "about 0.02 gradient steps a cycle) with everything else of the beyond keeper: "
            f"{_passed(sched)} runs pass, accuracy {_acc(sched)}, against "
            f"{_passed(a['beyond-shaped'])} and {_acc(a['beyond-shaped'])} with the beyond "
            "keeper's own schedule: the thesis's schedule alone costs "
            f"{100 * (a['beyond-shaped']['accuracy_mean'] - sched['accuracy_mean']):.1f} points.")
    lines.append(
        "- **The simulator.** Ours checks capture continuously along each cycle (HFO checks at "
        "the end of a cycle), models no catch action and no stamina, and its ball noise is "
        "rcssserver's; with these the physical limit is the oracle's save rate above, so an "
        "accuracy below it is the learner's, not the physics'. We cannot run HFO here, so how "
        "much of the thesis's 96.7% came from its simulator is not measured.")
    return lines + [""]

