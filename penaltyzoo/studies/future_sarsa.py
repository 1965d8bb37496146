"""The future-work study's SARSA comparison (issue 14, item 2; the thesis's section 7).

SARSA and expected SARSA (``agents/dqn/sarsa.py``: the DQN keeper with the on-policy target)
against Q-learning on the same network, schedule and seeds, with the shaped and the sparse
reward.  Q-learning here is the beyond keeper without Double DQN (a Q-learning target that SARSA
has no counterpart of), so that the target rule is the only difference; the beyond keeper itself
is shown beside them.
"""

from __future__ import annotations

from typing import Any

from penaltyzoo.studies.future_parts import Comparison, StudyResults
from penaltyzoo.studies.future_text import accuracy_verdict, config_table, trials_verdict

REWARDS = {"shaped": "beyond-shaped", "sparse": "beyond-sparse-direct"}
RULES = (("qlearning", "Q-learning"), ("sarsa", "SARSA"), ("expected-sarsa", "expected SARSA"))


def configs() -> list[str]:
    """Every config of the comparison: the three rules under each reward, the beyond keepers."""
    return [f"future-{rule}-{reward}" for reward in REWARDS for rule, _ in RULES] + list(
        REWARDS.values())


def _conclusions(r: StudyResults, reward: str) -> list[str]:
    q = r.aggs[f"future-qlearning-{reward}"]
    out = []
    for rule, label in RULES[1:]:
        a: dict[str, Any] = r.aggs[f"future-{rule}-{reward}"]
        out.append(f"- {reward} reward: {trials_verdict(a, q, label, 'Q-learning')}; "
                   f"{accuracy_verdict(a, q, label, 'Q-learning')}.")
    return out


def section(r: StudyResults) -> list[str]:
    rows = []
    for reward, beyond in REWARDS.items():
        rows += [(f"future-{rule}-{reward}", label, reward) for rule, label in RULES]
        rows.append((beyond, "Double Q-learning (the beyond keeper)", reward))
    md = ["SARSA bootstraps from the action the keeper takes next (expected SARSA from its "
          "epsilon-greedy expectation), so it values the policy that explores; Q-learning's max "
          "values the greedy one (`tests/test_sarsa.py` shows the two fixed points apart on a "
          "two-state cliff). Here the target rule is the only change to the beyond keeper "
          "(Double DQN off for all three rules: it is a Q-learning target); same seeds.", "",
          config_table(r, rows, ["config", "target rule", "reward"]), ""]
    for reward in REWARDS:
        md += _conclusions(r, reward)
    md += ["", "Exploration ends at epsilon 0.02 after 60 trials in these configs, so the "
           "on-policy and the greedy values nearly coincide once the keeper has learnt: the "
           "rules can differ only in how fast they get there.", ""]
    return md


COMPARISONS = [Comparison(name="sarsa", title="SARSA and expected SARSA against Q-learning",
                          configs=configs(), section=section)]
