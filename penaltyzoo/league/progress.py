"""What a running league shows: a progress bar over its generations and, every
``run.summary_every`` generations, the summary lines of :func:`penaltyzoo.league.metrics.
summary_text`, both computed from the state the league has just committed."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from penaltyzoo.league.config import LeagueConfig
from penaltyzoo.league.metrics import live_metrics, summary_text
from penaltyzoo.train.progress import progress_bar


def league_bar(enabled: bool, cfg: LeagueConfig, state: Mapping[str, Any]) -> Any:
    """A bar over the generations and the closing evaluations, or None."""
    done = state["generation"] + (state["stage"] == "done")
    return progress_bar(enabled, cfg.name, cfg.league.generations + 1, done, unit="gen")


def show_progress(bar: Any, state: Mapping[str, Any], cfg: LeagueConfig,
                  echo: Callable[[str], None] | None) -> None:
    """One generation more on ``bar``; the summary to ``echo`` when it is due."""
    metrics = live_metrics(state["entries"], state["payoff"], cfg)
    if bar is not None:
        bar.update(1)
        post = {"trials": state["trial"], "entries": len(state["entries"])}
        for key in ("keeper", "kicker"):
            if metrics.get(f"latest_{key}_exploitability") is not None:
                post[f"expl_{key}"] = f"{metrics[f'latest_{key}_exploitability']:.2f}"
        bar.set_postfix(post, refresh=False)
    if echo is not None and (state["generation"] % cfg.run.summary_every == 0
                             or state["stage"] == "done"):
        text = summary_text(state, cfg, metrics)
        if bar is not None:
            bar.write(text)             # above the progress bar, not through it
        else:
            echo(text)
