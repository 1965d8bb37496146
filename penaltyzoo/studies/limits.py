"""The limits the reproduction measures its learners against, with scripted keepers.

* the **physical limit**: the oracle keeper (it predicts where the ball meets its line and
  dashes there) against the thesis's kicker, with the ball's noise on and off;
* the **binned ceiling**: the angle-bin keeper (``agents/angle_bin.py``, registered as
  ``angle-bin``), a hand-written rule on the thesis's 5 x 5 observation, a lower bound on what
  that observation allows.
"""

from __future__ import annotations

from typing import Any

from penaltyzoo.analysis.stats import wilson_interval
from penaltyzoo.core.seeds import derive_seed, trial_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.play.agent import build_agent
from penaltyzoo.play.match import Match


def _save_rate(match: Match, trials: int, seed: int) -> dict[str, Any]:
    """Greedy trials (trial seeds of ``seed``): the saves' share with its 95% Wilson interval."""
    saves = sum(match.play(trial_seed(seed, t), learn=False)["outcome"] == "save"
                for t in range(trials))
    lo, hi = wilson_interval(saves, trials)
    return {"trials": trials, "save_rate": saves / trials, "ci95": [lo, hi]}


def oracle_limit(env_kwargs: dict[str, Any], trials: int, seed: int) -> dict[str, Any]:
    """The oracle keeper's save rate against the thesis's kicker, with noise on and off."""
    out = {}
    for noise in (True, False):
        env = raw_env(**{**env_kwargs, "noise": noise})
        match = Match(env, build_agent("oracle", "keeper", env, seed),
                      build_agent("spread", "kicker", env, derive_seed(seed, "kicker"),
                                  angle_range=[-30, 30]))
        out["noise_on" if noise else "noise_off"] = _save_rate(match, trials, seed)
    return out


def binned_ceiling(env_kwargs: dict[str, Any], trials: int, seed: int) -> dict[str, Any]:
    """The angle-bin keeper's save rate on the thesis's 5 x 5 observation (dash toward the
    ball's angle bin): a lower bound on what that observation allows."""
    env = raw_env(**{**env_kwargs, "keeper_observation": "thesis"})
    match = Match(env, build_agent("angle-bin", "keeper", env, seed),
                  build_agent("spread", "kicker", env, derive_seed(seed, "kicker")))
    return _save_rate(match, trials, seed)
