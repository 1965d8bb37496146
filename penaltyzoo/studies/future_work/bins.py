"""The future-work study's comparison of finer bins near the keeper (issue 14, item 5; the
thesis's last suggestion).

The thesis observation with more distance bins close to the keeper (non-uniform edges,
``configs/future-bins-*.toml``) against its 5 x 5 bins and the kinematic observation, on the
thesis's learner (thesis-shaped) and on the beyond learner (beyond-shaped), same seeds.
"""

from __future__ import annotations

from collections.abc import Callable

from penaltyzoo.analysis import numbers
from penaltyzoo.studies.future_work.parts import Comparison, StudyResults
from penaltyzoo.studies.future_work.text import accuracy_verdict, config_table, trials_verdict

LEARNERS = {
    "the thesis's learner": {"5 x 5 bins": "thesis-shaped",
                             "finer bins near the keeper": "future-bins-thesis-fine",
                             "kinematic": "future-bins-thesis-kinematic"},
    "the beyond learner": {"5 x 5 bins": "future-bins-beyond-5x5",
                           "finer bins near the keeper": "future-bins-beyond-fine",
                           "kinematic": "beyond-shaped"},
}


def section_of(learner: str) -> Callable[[StudyResults], list[str]]:
    """The section of the comparison on ``learner`` (a key of :data:`LEARNERS`)."""
    by_obs = LEARNERS[learner]

    def section(r: StudyResults) -> list[str]:
        rows = [(config, obs) for obs, config in by_obs.items()]
        fine, coarse = r.aggs[by_obs["finer bins near the keeper"]], r.aggs[by_obs["5 x 5 bins"]]
        best = max(by_obs, key=lambda o: r.aggs[by_obs[o]]["accuracy_mean"])
        return ["The finer observation keeps the thesis's five angle bins and splits the "
                "distance to the ball into eight bins with edges at 0, 0.5, 1, 1.5, 2, 3, 4.5, "
                "6.5 and 10.5 m (five of them within 2 m of the keeper, where the 5 x 5 "
                f"observation has one bin of 2.1 m). {learner[0].upper()}{learner[1:]}, shaped "
                "reward, same seeds.", "",
                config_table(r, rows, ["config", "observation"]), "",
                f"- {accuracy_verdict(fine, coarse, 'finer bins', '5 x 5 bins')}; "
                f"{trials_verdict(fine, coarse, 'finer bins', '5 x 5 bins')}. The most accurate "
                f"observation is {best} "
                f"({numbers.rate(r.aggs[by_obs[best]]['accuracy_mean'])}).", ""]
    return section


COMPARISONS = [Comparison(name=f"bins-{key}", title=f"Finer bins near the keeper: {learner}",
                          configs=list(LEARNERS[learner].values()), section=section_of(learner))
               for key, learner in (("thesis", "the thesis's learner"),
                                    ("beyond", "the beyond learner"))]
