"""The future-work study's comparison of finer bins near the keeper (issue 14, item 5; the
thesis's last suggestion).

The thesis observation with more distance bins close to the keeper (non-uniform edges,
``configs/future-bins-*.toml``) against its 5 x 5 bins and the kinematic observation, on the
thesis's learner (thesis-shaped) and on the beyond learner (beyond-shaped), same seeds.
"""

from __future__ import annotations

from penaltyzoo.analysis.report_kit import pct
from penaltyzoo.studies.future_parts import Comparison, StudyResults
from penaltyzoo.studies.future_text import accuracy_verdict, config_table, trials_verdict

LEARNERS = {
    "the thesis's learner": {"5 x 5 bins": "thesis-shaped",
                             "finer bins near the keeper": "future-bins-thesis-fine",
                             "kinematic": "future-bins-thesis-kinematic"},
    "the beyond learner": {"5 x 5 bins": "future-bins-beyond-5x5",
                           "finer bins near the keeper": "future-bins-beyond-fine",
                           "kinematic": "beyond-shaped"},
}


def section(r: StudyResults) -> list[str]:
    rows = [(config, learner, obs) for learner, by_obs in LEARNERS.items()
            for obs, config in by_obs.items()]
    md = ["The finer observation keeps the thesis's five angle bins and splits the distance to "
          "the ball into eight bins with edges at 0, 0.5, 1, 1.5, 2, 3, 4.5, 6.5 and 10.5 m "
          "(five of them within 2 m of the keeper, where the 5 x 5 observation has one bin of "
          "2.1 m). Shaped reward, same seeds.", "",
          config_table(r, rows, ["config", "learner", "observation"]), ""]
    for learner, by_obs in LEARNERS.items():
        fine, coarse = r.aggs[by_obs["finer bins near the keeper"]], r.aggs[by_obs["5 x 5 bins"]]
        best = max(by_obs, key=lambda o: r.aggs[by_obs[o]]["accuracy_mean"])
        md.append(f"- {learner}: {accuracy_verdict(fine, coarse, 'finer bins', '5 x 5 bins')}; "
                  f"{trials_verdict(fine, coarse, 'finer bins', '5 x 5 bins')}. The most "
                  f"accurate observation is {best} "
                  f"({pct(r.aggs[by_obs[best]]['accuracy_mean'])}).")
    return md + [""]


COMPARISONS = [Comparison(name="bins", title="Finer bins near the keeper",
                          configs=[c for by_obs in LEARNERS.values() for c in by_obs.values()],
                          section=section)]
