"""``penaltyzoo reproduce side-bias``: why the thesis's keeper had a weak side, and what fixes it.

The thesis found its transfer-learned keeper strong on one side and weak on the other
(section 4.2.1), guessed at an uneven shot distribution or the network's size, and could not fix
it by training on the weak side.  Here every variant trains through the thesis's four phases for
the thesis's own mean number of trials per phase (844, 1930, 1769, 2943: so every keeper reaches
phase 4, as the thesis's did), is evaluated greedily for 1000 trials against the full kicker,
and its side bias is tested (Fisher, alpha 0.05).  Causes are tested by changing one thing;
remedies by adding one.  Every number in the report is computed from the runs.
"""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy.stats import fisher_exact, spearmanr

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.figures import pyplot, save_figure
from penaltyzoo.analysis.report_kit import markdown_table, present
from penaltyzoo.analysis.stats import mean_ci, wilson_interval
from penaltyzoo.analysis.tables import side_bias
from penaltyzoo.core.provenance import header_lines, provenance, run_commits
from penaltyzoo.play.records import read_records
from penaltyzoo.studies.seed_sets import check_held_out, seeds_text
from penaltyzoo.train.config import config_to_dict, dump_toml, load_config
from penaltyzoo.train.experiment import run_jobs

THESIS_PHASE_TRIALS = (844, 1930, 1769, 2943)
ALPHA = 0.05


def _fixed_budgets(d: dict[str, Any]) -> dict[str, Any]:
    for phase, n in zip(d["phases"], THESIS_PHASE_TRIALS, strict=True):
        phase["promotion"] = {"rule": "never"}
        phase["max_trials"] = n
    return d


def _keeper(**args: Any) -> Callable[[dict[str, Any]], dict[str, Any]]:
    def edit(d: dict[str, Any]) -> dict[str, Any]:
        d["keeper"]["args"] = {**d["keeper"].get("args", {}), **args}
        return d
    return edit


def _offset(degrees: float) -> Callable[[dict[str, Any]], dict[str, Any]]:
    """Every phase's kicker shifted toward the keeper's left: an uneven shot distribution."""
    def edit(d: dict[str, Any]) -> dict[str, Any]:
        for phase in d["phases"]:
            phase["kicker"]["args"] = {**phase["kicker"].get("args", {}), "offset": degrees}
        return d
    return edit


def _weak_side_phase(d: dict[str, Any]) -> dict[str, Any]:
    """The thesis's remedy: after phase 2, find the weak side and train against shots there."""
    remedy = {"name": "phase2b-weak-side", "remedy": "weak_side", "probe_trials": 200,
              "max_trials": 1000, "promotion": {"rule": "never"},
              "kicker": {"spec": "corner", "args": {"probability": 0.9,
                                                    "angle_range": [8, 30]}}}
    d["phases"] = d["phases"][:2] + [remedy] + d["phases"][2:]
    return d


def _both(*edits: Callable[[dict[str, Any]], dict[str, Any]]
          ) -> Callable[[dict[str, Any]], dict[str, Any]]:
    def edit(d: dict[str, Any]) -> dict[str, Any]:
        for e in edits:
            d = e(d)
        return d
    return edit


# The thesis's settings barely learn in this simulator (results/thesis-reproduction.md), so the
# guesses are also tested on a keeper that learns while keeping the thesis's observation,
# network and reward: Adam at lr 0.001, MSE, one update every step.
_LEARNS = _keeper(lr=0.001, loss="mse", train_every=1)

# (name, role, description, edit of the baseline config)
VARIANTS: list[tuple[str, str, str, Callable[[dict[str, Any]], dict[str, Any]] | None]] = [
    ("baseline", "baseline", "the thesis's keeper and curriculum as the text describes them",
     None),
    ("uneven-shots", "cause", "baseline with every kicker shifted 5 degrees toward the keeper's "
     "left (an uneven shot distribution, the thesis's first guess)", _offset(5.0)),
    ("wide-network", "cause", "baseline with a 64 x 64 network (the thesis's second guess)",
     _keeper(hidden=[64, 64])),
    ("learning", "baseline", "a keeper that learns: lr 0.001, MSE, an update every step; the "
     "thesis's observation, 10 x 10 network and sparse reward", _LEARNS),
    ("learning-uneven-shots", "cause", "the learning keeper against kickers shifted 5 degrees "
     "to its left", _both(_LEARNS, _offset(5.0))),
    ("learning-wide-network", "cause", "the learning keeper with a 64 x 64 network",
     _both(_LEARNS, _keeper(hidden=[64, 64]))),
    ("learning-weak-side-phase", "remedy", "the thesis's remedy on the learning keeper: after "
     "phase 2 a probe finds the weak side, then 1000 trials against a kicker aiming there (90%)",
     _both(_LEARNS, _weak_side_phase)),
    ("learning-mirror", "remedy", "the learning keeper with mirror-symmetry augmentation of the "
     "replay", _both(_LEARNS, _keeper(mirror=True))),
    ("learning-symmetric", "remedy", "the learning keeper with a mirror-equivariant Q-network "
     "(symmetric: a reflected state gets the reflected greedy action by construction)",
     _both(_LEARNS, _keeper(symmetric=True))),
]


def study_configs(configs_dir: Path, out_dir: Path) -> dict[str, Path]:
    """Write the study's configs, derived from the committed thesis-sparse-curriculum."""
    base = config_to_dict(load_config(configs_dir / "thesis-sparse-curriculum.toml"))
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {}
    for name, _, _, edit in VARIANTS:
        d = _fixed_budgets(copy.deepcopy(base))
        if edit is not None:
            d = edit(d)
        d["name"] = f"side-bias--{name}"
        path = out_dir / f"{d['name']}.toml"
        path.write_text(dump_toml(d), encoding="utf-8")
        load_config(path)
        paths[name] = path
    beyond = configs_dir / "beyond-sparse-curriculum.toml"
    paths["beyond"] = beyond
    return paths


def _per_seed(run_dir: Path, summary: dict[str, Any]) -> dict[str, Any]:
    df = read_records(run_dir)
    ev = df[df["phase"] == "eval"]
    b = side_bias(ev, alpha=ALPHA).iloc[0]
    diag = summary.get("keeper", {}).get("diagnostics", {})
    dead = diag.get("dead_units") or []
    return {"seed": summary["seed"], "bias": float(b["bias"]), "p_value": float(b["p_value"]),
            "weak_side": b["weak_side"], "save_rate": float((ev["outcome"] == "save").mean()),
            "save_rate_left": float(b["save_rate_left"]),
            "save_rate_right": float(b["save_rate_right"]),
            "dead_units_last": float(dead[-1]) if dead else math.nan,
            "top_action_share": float(diag.get("greedy_top_action_share", math.nan)),
            "probe": summary.get("probes")}


def run_study(seeds: Sequence[int], runs: Path, out: Path, configs_dir: Path,
              workers: int | None = None, command: str = "", progress: bool = True,
              held_out: Sequence[int] = ()) -> Path:
    """Train every variant under ``seeds`` (and ``held_out``: seeds reported beside them) and
    write ``<out>/side-bias.md``; returns its path."""
    seeds, held = list(seeds), check_held_out(seeds, held_out)
    paths = study_configs(configs_dir, runs / "derived-configs")
    jobs = [(str(p), s, str(runs / name / f"seed{s}")) for name, p in paths.items()
            for s in seeds + held]
    summaries = run_jobs(jobs, workers, command=command, progress=progress,
                         desc="side-bias runs")
    commits = run_commits(summaries)
    rows = []
    for (path, _seed, run_dir), summary in zip(jobs, summaries, strict=True):
        name = next(n for n, p in paths.items() if str(p) == path)
        rows.append({"variant": name, **_per_seed(Path(run_dir), summary)})
    df = pd.DataFrame(rows)
    mine = df[df["seed"].isin(seeds)].reset_index(drop=True)
    (runs / "side-bias-per-seed.json").write_text(mine.to_json(orient="records", indent=2))
    theirs = df[df["seed"].isin(held)].reset_index(drop=True) if held else None
    return write_side_bias(out, runs, seeds, mine, command, commits, theirs)


# --------------------------------------------------------------------------- the report


def _summary_table(df: pd.DataFrame) -> pd.DataFrame:
    roles = {name: (role, desc) for name, role, desc, _ in VARIANTS}
    roles["beyond"] = ("remedy", "the beyond keeper (configs/beyond-sparse-curriculum.toml)")
    out = []
    for name, g in df.groupby("variant", sort=False):
        k, n = int(g["weak_side"].isin(["left", "right"]).sum()), len(g)
        lo, hi = wilson_interval(k, n)
        m, blo, bhi = mean_ci(g["bias"].abs().tolist())
        sm, slo, shi = mean_ci(g["save_rate"].tolist())
        blo, slo = max(blo, 0.0), max(slo, 0.0)      # a t interval knows nothing of [0, 1]
        bhi, shi = min(bhi, 1.0), min(shi, 1.0)
        out.append({
            "variant": name, "role": roles[name][0], "what": roles[name][1],
            "one-sided seeds": f"{k}/{n} ({numbers.rate_interval(k / n, lo, hi)})",
            "weak left / right": f"{int((g['weak_side'] == 'left').sum())} / "
                                 f"{int((g['weak_side'] == 'right').sum())}",
            "mean |bias index|": numbers.points_interval(m, blo, bhi, signed=False),
            "mean save rate on target": numbers.rate_interval(sm, slo, shi),
            "mean dead units, last layer": numbers.rate(float(g["dead_units_last"].mean())),
            "mean top greedy action share": numbers.rate(float(g["top_action_share"].mean())),
        })
    return pd.DataFrame(out)


def _figure_bias(df: pd.DataFrame, path: Path) -> Path:
    plt = pyplot()
    names = list(dict.fromkeys(df["variant"]))
    fig, ax = plt.subplots(figsize=(9, 4))
    for i, name in enumerate(names):
        g = df[df["variant"] == name]
        sig = g["weak_side"].isin(["left", "right"])
        jitter = np.linspace(-0.15, 0.15, len(g))
        ax.scatter(i + jitter[~sig.to_numpy()], 100 * g["bias"][~sig], color="grey", s=18)
        ax.scatter(i + jitter[sig.to_numpy()], 100 * g["bias"][sig], color="tab:red", s=18)
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_xticks(range(len(names)), names, rotation=20, ha="right", fontsize=8)
    ax.set_xlabel("variant (one dot a seed)")
    ax.set_ylabel("bias index: save rate on target\nleft - right (pts)")
    ax.set_title("Side bias per seed, each seed's evaluation trials (red: significant at 0.05)",
                 fontsize=10)
    return save_figure(fig, path)


def _figure_dead(df: pd.DataFrame, path: Path) -> Path:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.scatter(100 * df["dead_units_last"], 100 * df["bias"].abs(), s=14)
    ax.set_xlabel("dead units in the last hidden layer (%)")
    ax.set_ylabel("|bias index| (pts)")
    ax.set_title("Dead units and one-sidedness, every run's evaluation trials", fontsize=10)
    return save_figure(fig, path)


def _one_sided(g: pd.DataFrame) -> int:
    return int(g["weak_side"].isin(["left", "right"]).sum())


def _findings(df, base, valid, rho, p_rho, remedy_runs, after) -> list[str]:
    """The report's sentences, each one following from the numbers it quotes."""
    def v(name: str) -> pd.DataFrame:
        return df[df["variant"] == name]

    def summary(name: str) -> str:
        g = v(name)
        return (f"{_one_sided(g)} of {len(g)} one-sided, mean |bias index| "
                f"{numbers.points(float(g['bias'].abs().mean()), signed=False)}, mean save rate on "
                f"target {numbers.rate(float(g['save_rate'].mean()))}")

    lines = [f"- **How often.** The thesis-faithful curriculum: {summary('baseline')}. The "
             f"keeper that learns: {summary('learning')}."]
    for keeper, shifted in (("baseline", "uneven-shots"), ("learning", "learning-uneven-shots")):
        b, u = v(keeper), v(shifted)
        ul, ur = int((u["weak_side"] == "left").sum()), int((u["weak_side"] == "right").sum())
        bl, br = int((b["weak_side"] == "left").sum()), int((b["weak_side"] == "right").sum())
        # more shots to the keeper's left should, if the guess holds, leave its right weak
        p_shift = fisher_exact([[ur, ul], [br, bl]])[1] if (ul + ur) and (bl + br) else math.nan
        follows = p_shift < ALPHA and ur / max(ul + ur, 1) > br / max(bl + br, 1)
        lines.append(
            f"- **An uneven shot distribution** ({keeper} keeper, kickers 5 degrees to its "
            f"left): weak left / right {ul} / {ur}, against {bl} / {br} without the shift "
            f"(Fisher p = {numbers.p_value(p_shift)}); mean bias index "
            f"{numbers.points(float(u['bias'].mean()))} against "
            f"{numbers.points(float(b['bias'].mean()))}. "
            + ("The weak side follows the shots: the guess holds." if follows else
               "The weak side does not follow the shots at this number of seeds."))
    for keeper, wide in (("baseline", "wide-network"), ("learning", "learning-wide-network")):
        lines.append(f"- **The network's size** ({keeper} keeper, 64 x 64): {summary(wide)}; "
                     f"with 10 x 10: {summary(keeper)}.")
    top = valid.dropna(subset=["top_action_share"])
    rho_top, p_top = (spearmanr(top["top_action_share"], top["bias"].abs())
                      if len(top) > 2 else (math.nan, math.nan))
    lines.append(
        f"- **Collapse.** Across all {len(valid)} DQN runs, |bias index| against the share of "
        f"dead units in the last hidden layer: Spearman's rho = {numbers.decimal(rho, 2)} "
        f"(p = {numbers.p_value(p_rho)}); "
        f"against the share of states whose greedy action is the keeper's most common one: "
        f"rho = {numbers.decimal(rho_top, 2)} (p = {numbers.p_value(p_top)}). "
        + ("A keeper that answers most states with one action saves one side's shots and few of "
           "the other's." if p_top < ALPHA and rho_top > 0 else
           "Neither association is significant at this number of runs."
           if p_top >= ALPHA and p_rho >= ALPHA else ""))
    lines.append(
        f"- **The thesis's remedy** (learning keeper): {summary('learning-weak-side-phase')}. "
        f"Of {len(remedy_runs)} keepers after it: still weak on the side the probe found "
        f"{after['same side']}, weak on the other side {after['other side']}, balanced "
        f"{after['balanced']}.")
    lines.append(f"- **Mirror augmentation** (learning keeper): {summary('learning-mirror')}.")
    lines.append(f"- **A symmetric network** (learning keeper): {summary('learning-symmetric')}.")
    lines.append(f"- **The beyond keeper**: {summary('beyond')}.")
    return lines + [""]


def _findings_of(df: pd.DataFrame) -> list[str]:
    """The report's findings from one seed set's runs."""
    base = df[df["variant"] == "baseline"]
    valid = df.dropna(subset=["dead_units_last"])
    rho, p_rho = spearmanr(valid["dead_units_last"], valid["bias"].abs()) if len(valid) > 2 \
        else (math.nan, math.nan)
    remedy_runs = [r for r in df[df["variant"] == "learning-weak-side-phase"].to_dict("records")
                   if r["probe"]]
    after = {"same side": 0, "other side": 0, "balanced": 0}
    for r in remedy_runs:
        probed = next(iter(r["probe"].values()))["weak_side"]
        if r["weak_side"] not in ("left", "right"):
            after["balanced"] += 1
        else:
            after["same side" if r["weak_side"] == probed else "other side"] += 1
    return _findings(df, base, valid, rho, p_rho, remedy_runs, after)


def _held_out(mine: pd.DataFrame, theirs: pd.DataFrame, seeds: list[int]) -> list[str]:
    """The summary on the study's seeds beside the held-out ones, and the findings again."""
    names = (seeds_text(seeds), f"held-out {seeds_text(sorted(set(theirs['seed'])))}")
    a, b = _summary_table(mine), _summary_table(theirs)
    cols = ("one-sided seeds", "mean |bias index|", "mean save rate on target")
    table = pd.DataFrame({"variant": a["variant"], **{
        f"{c}, {n}": t[c] for c in cols for n, t in zip(names, (a, b), strict=True)}})
    return [f"## {names[0][0].upper()}{names[0][1:]} beside {names[1]}", "",
            f"Every variant trained again under {names[1]}, which no variant was tuned on, and "
            "measured alike.", "", markdown_table(table), "", f"### Findings on {names[1]}", "",
            *_findings_of(theirs)]


def answer(df: pd.DataFrame) -> list[str]:
    """The report's answer, for its first lines: how often the thesis's keeper is one-sided,
    and which variant is one-sided least often."""
    def line(name: str, what: str) -> str:
        g = df[df["variant"] == name]
        return (f"- {what} (`{name}`): one-sided in {_one_sided(g)} of {len(g)} seeds, mean "
                f"|bias index| {numbers.points(float(g['bias'].abs().mean()), signed=False)}")

    share = df.groupby("variant", sort=False)["weak_side"].agg(
        lambda w: float(w.isin(["left", "right"]).mean()))
    least = str(share.idxmin())
    lines = [line("baseline", "The thesis-faithful curriculum keeper")]
    if least != "baseline":
        lines.append(line(least, "One-sided least often"))
    return [*lines, "- One-sided: Fisher's test of the left and right save rates on target "
            f"significant at {ALPHA}, on each seed's evaluation trials.", ""]


def _per_seed_table(df: pd.DataFrame) -> str:
    """Every seed's row, its numbers written as the reports write them."""
    shares = [c for c in ("dead_units_last", "top_action_share") if c in df.columns]
    shown = present(df.drop(columns=["probe"] + shares))
    for c in shares:
        shown[c] = [numbers.rate(x) for x in df[c]]
    return markdown_table(shown)


def write_side_bias(out: Path, runs: Path, seeds: list[int], df: pd.DataFrame,
                    command: str, commits: str = "", held: pd.DataFrame | None = None) -> Path:
    """``<out>/side-bias.md`` and its figures from the runs' per-seed rows ``df`` (``held``:
    the held-out seeds' rows, reported beside them)."""
    fig_dir = out / "side-bias"
    fig_dir.mkdir(parents=True, exist_ok=True)
    table = _summary_table(df)
    md = ["# Side bias: how often, why, and what fixes it", "", *answer(df)]
    md += header_lines(provenance(command, seeds))
    if held is not None:
        md.append(f"- held-out seeds: {sorted(set(held['seed']))}")
    md += [f"- runs: `{runs}`, trained at {commits}", "",
           "Every variant trains the thesis's DQN keeper without intermediate rewards through the "
           "curriculum of `configs/thesis-sparse-curriculum.toml` (0, 8, 15, 30 degrees), each "
           "phase for the thesis's mean number of trials "
           f"({', '.join(map(str, THESIS_PHASE_TRIALS))}), so every keeper reaches phase 4 as "
           "the thesis's did. It is then evaluated greedily "
           "over 1000 trials against the full [-30, 30] kicker. One-sided means Fisher's exact "
           f"test of the left and right save rates on target is significant at {ALPHA}; the bias "
           "index is the left save rate minus the right one. Sides are the keeper's own (its "
           "left is +y).", ""]
    md += ["## The answer in numbers", "", markdown_table(table), ""]
    md += _findings_of(df)
    f1 = _figure_bias(df, fig_dir / "bias-per-seed.png")
    f2 = _figure_dead(df, fig_dir / "dead-units-vs-bias.png")
    md += ["## Figures", "", f"![bias per seed]({fig_dir.name}/{f1.name})", "",
           f"![dead units and bias]({fig_dir.name}/{f2.name})", ""]
    md += ["## Per seed", "", _per_seed_table(df), ""]
    if held is not None:
        md += _held_out(df, held, seeds)
    path = out / "side-bias.md"
    path.write_text("\n".join(md) + "\n", encoding="utf-8")
    (runs / "side-bias-table.json").write_text(json.dumps(table.to_dict("records"), indent=2))
    return path
