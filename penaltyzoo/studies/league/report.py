"""``results/league.md`` from a league study's results (:mod:`penaltyzoo.studies.league.study`):
per config, ``V_grid`` with its interval and mixtures, the meta-strategies' NashConv, guaranteed
save rate and wall time over seeds, the issue's targets checked seed by seed, and the figure of
NashConv against training trials."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.figures import pyplot, save_figure
from penaltyzoo.analysis.report_kit import (
    Block,
    bullets,
    heading,
    image,
    paragraph,
    render_markdown,
    table,
)
from penaltyzoo.core.files import atomic_write_json, atomic_write_text
from penaltyzoo.core.provenance import header_lines
from penaltyzoo.league.game.game_solution import GameValue
from penaltyzoo.league.reports.verdict import shipped_doc
from penaltyzoo.studies.league.study import over_seeds

# issue 12's targets for the best meta-strategy, in every seed
GUARANTEE_SLACK = 0.01     # guarantees at least V_grid minus 1 point against every pure shot
NASH_CONV_MAX = 0.03       # NashConv at most 3 points


def _mean_cell(stats: pd.Series, kind: str) -> str:
    """A figure's mean over seeds [its interval] as a rate (``kind`` "rate"), an unsigned
    difference of rates ("points") or minutes ("minutes": ``stats`` in seconds)."""
    mean, low, high = stats["mean"], stats["low"], stats["high"]
    if kind == "minutes":
        mean, low, high = mean / 60, low / 60, high / 60
        shown = numbers.decimal(mean)
        spread = f"[{numbers.decimal(low)}, {numbers.decimal(high)}]"
    elif kind == "points":
        shown, spread = numbers.points(mean, signed=False), numbers.interval(low, high)
    else:
        shown, spread = numbers.rate(mean), numbers.interval(low, high)
    return f"{shown} {spread}" if stats["seeds"] > 1 else f"{shown} (1 seed)"


def shortfalls(league: Mapping[str, Any], gv: GameValue) -> list[str]:
    """How one league's row misses the targets, in words; empty if it meets them."""
    floor = gv.value - GUARANTEE_SLACK
    short = []
    if league["kicker_best_response"] < floor:
        short.append(f"guarantees {numbers.rate(league['kicker_best_response'])} < "
                     f"{numbers.rate(floor)}")
    if league["nash_conv"] > NASH_CONV_MAX:
        short.append(f"NashConv {numbers.points(league['nash_conv'], signed=False)} > "
                     f"{numbers.points(NASH_CONV_MAX, 0, signed=False)}")
    return short


def meta_table(rows: pd.DataFrame, gv: GameValue | None) -> pd.DataFrame:
    """One row per meta-strategy: mean [95% t-interval over seeds] of each figure, and whether
    the targets hold in every seed."""
    # NashConv is two gains of at most 100 points each; a save rate lies in [0, 100%]
    nash = over_seeds(rows, "nash_conv", (0.0, 2.0))
    guar = over_seeds(rows, "kicker_best_response", (0.0, 1.0))
    wall = over_seeds(rows, "wall_seconds", (0.0, np.inf))
    out = []
    for (config, meta), _ in nash.iterrows():
        mine = rows[(rows["config"] == config) & (rows["meta"] == meta)]
        row = {"meta-strategy": meta, "seeds": int(nash.loc[(config, meta), "seeds"]),
               "NashConv": _mean_cell(nash.loc[(config, meta)], "points"),
               "Nash keeper's guaranteed save rate": _mean_cell(guar.loc[(config, meta)],
                                                                "rate"),
               "wall time (min)": _mean_cell(wall.loc[(config, meta)], "minutes")}
        if gv is not None:
            met = sum(not shortfalls(r, gv) for r in mine.to_dict("records"))
            row["targets met"] = f"{met} of {len(mine)} seeds"
        out.append(row)
    return pd.DataFrame(out)


def _per_seed(rows: pd.DataFrame) -> pd.DataFrame:
    def iv(r: Mapping[str, Any], key: str) -> str:
        return numbers.rate_interval(r[key], r[key + "_low"], r[key + "_high"])

    def gain(r: Mapping[str, Any], key: str) -> str:
        return numbers.points_interval(r[key], r[key + "_low"], r[key + "_high"], signed=False)

    return pd.DataFrame([{"meta": r["meta"], "seed": r["seed"], "trials": r["trials"],
                          "league value": numbers.rate(r["league_value"]),
                          "guaranteed (worst pure shot)": iv(r, "kicker_best_response"),
                          "best keeper response": iv(r, "keeper_best_response"),
                          "NashConv": gain(r, "nash_conv")} for r in rows.to_dict("records")])


def plot_curves(curves: pd.DataFrame, path: Path, title: str) -> Path:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    for meta, group in curves.groupby("meta", sort=False):
        mean = group.groupby("trials")["nash_conv"].mean()
        ax.plot(mean.index, 100 * mean.to_numpy(), marker="o", label=meta)
    ax.set_xlabel("training trials (each league's, per meta-strategy)")
    ax.set_ylabel("estimated NashConv (pts), mean over seeds")
    ax.set_title(title)
    ax.axhline(100 * NASH_CONV_MAX, color="grey", linestyle=":", label="target")
    ax.legend()
    return save_figure(fig, path)


def targets_verdict(rows: pd.DataFrame, gv: GameValue | None) -> str:
    """Which meta-strategies meet the targets in every seed, and for each other one the seeds
    that miss them and by what."""
    if gv is None:
        return "No V_grid measured for this game: the targets cannot be checked."
    floor = gv.value - GUARANTEE_SLACK
    reached, misses = [], []
    for meta, mine in rows.groupby("meta", sort=False):
        why = []
        for r in mine.sort_values("seed").to_dict("records"):
            short = shortfalls(r, gv)
            if short:
                why.append(f"seed {r['seed']} " + " and ".join(short))
        if why:
            misses.append(f"{meta} ({'; '.join(why)})")
        else:
            reached.append(meta)
    text = (f"Targets (the Nash keeper guarantees at least V_grid - 1 point = "
            f"{numbers.rate(floor)} "
            f"against every {_pure(gv)}, and NashConv at most "
            f"{numbers.points(NASH_CONV_MAX, 0, signed=False)}, in every seed): reached by "
            f"{', '.join(reached) if reached else 'none'}")
    return text + (f"; missed by {', '.join(misses)}." if misses else ".")


def _pure(gv: GameValue | None) -> str:
    """The kicker's pure strategies in words: a waiting kicker's are timed, not plain shots."""
    if gv is not None and gv.env.get("kicker_may_wait"):
        return "timed strategy (a shot at the first or last cycle, or the reactive kicker's)"
    return "pure shot"


def response_table(responses: pd.DataFrame) -> pd.DataFrame:
    """Per keeper learner of the psro leagues: how far its snapshots' save rates against the
    mixtures they trained against fall below the grid's best plan against the same mixtures."""
    rows = []
    for learner, r in responses.groupby("learner", sort=False):
        rows.append({"keeper learner": learner, "snapshots": len(r),
                     "its save rate (mean)": numbers.rate(r["rate"].mean()),
                     "grid's best plan (mean)": numbers.rate(r["grid_rate"].mean()),
                     "gap, mean": numbers.points(r["gap"].mean()),
                     "gap, last snapshot of each seed": ", ".join(
                         numbers.points(g) for g in r.groupby("seed")["gap"].last())})
    return pd.DataFrame(rows)


def config_blocks(config: str, rows: pd.DataFrame, curves: pd.DataFrame,
                  gv: GameValue | None, out: Path,
                  responses: pd.DataFrame | None = None) -> list[Block]:
    blocks: list[Block] = [heading(2, f"`{config}`")]
    if gv is not None:
        lo, hi = gv.value_interval
        mix = ", ".join(f"{k} {numbers.rate(w)}" for k, w in gv.keeper_mix.items() if w > 1e-3)
        kmix = ", ".join(f"{k} {numbers.rate(w)}" for k, w in gv.kicker_mix.items() if w > 1e-3)
        blocks.append(bullets([
            f"`V_grid` ({gv.name}) = {numbers.rate_interval(gv.value, lo, hi)}: "
            f"what scripted run-up plans guarantee ({shipped_doc(gv)})",
            f"keeper's Nash mixture: {mix}", f"kicker's Nash mixture: {kmix}"]))
    t = meta_table(rows, gv)
    blocks += [paragraph("Mean over seeds [95% t-interval over seeds, cut to the values the "
                         "figure can take: 0-100% for a save rate, 0-200 pts for NashConv]. "
                         "NashConv = the kicker's gain by "
                         f"its best {_pure(gv)} against the Nash keeper plus the keeper's gain by "
                         "its best response found (the scripted grid or a fresh DQN) against "
                         "the Nash kicker; 0 is an exact equilibrium."), table(t),
               paragraph(targets_verdict(rows, gv)), paragraph("Each league:"),
               table(_per_seed(rows))]
    if responses is not None and not responses.empty:
        blocks += [paragraph("Each psro keeper learner as a best response: every snapshot's "
                             "save rate against the kicker mixture it trained against (from the "
                             "evaluation matches), less the scripted grid's best plan against "
                             "the same mixture (the grid's rows weighted by each kicker's "
                             "evaluated shots). Near 0 is a good best-response learner; PSRO "
                             "reaches the equilibrium only with one."),
                   table(response_table(responses))]
    if not curves.empty:
        name = f"league_nash_conv_{config}.png"
        plot_curves(curves, out / name, f"{config}: NashConv over training")
        blocks.append(image(name, "NashConv estimated at each generation from the league's "
                                  "probes and the scripted grid, mean over seeds"))
    return blocks


def answer(rows: pd.DataFrame, reference: Callable[[str], GameValue | None]) -> list[str]:
    """The report's answer, for its first lines: per config, the targets' verdict (one line a
    config)."""
    return [f"`{config}`: {targets_verdict(rows[rows['config'] == config], reference(config))}"
            for config in dict.fromkeys(rows["config"])]


def write_study_report(result: Mapping[str, Any], out: Path, prov: Mapping[str, Any],
                       reference: Callable[[str], GameValue | None], expected: str = ""
                       ) -> Path:
    """``out/league.md``, its figures and ``out/league-study.json``."""
    out.mkdir(parents=True, exist_ok=True)
    rows, curves = pd.DataFrame(result["rows"]), pd.DataFrame(result["curves"])
    responses = pd.DataFrame(result.get("responses", []))
    header = [line[2:] for line in header_lines(prov)]
    if result.get("run_commits"):
        header.append(f"runs: `{result['runs']}` (one folder per league; rerunning the command "
                      f"resumes them), trained at {result['run_commits']}")
    blocks: list[Block] = [heading(1, "League self-play against the game's equilibrium"),
                           bullets(answer(rows, reference)), bullets(header)]
    if expected:
        blocks.append(paragraph(expected))
    for config in dict.fromkeys(rows["config"]):
        mine = curves[curves["config"] == config] if not curves.empty else curves
        theirs = (responses[responses["config"] == config] if not responses.empty
                  else responses)
        blocks += config_blocks(config, rows[rows["config"] == config], mine,
                                reference(config), out, theirs)
    atomic_write_json(out / "league-study.json", {**result, "provenance": dict(prov)})
    return atomic_write_text(out / "league.md", render_markdown(blocks))
