"""``penaltyzoo reproduce future-work``: the thesis's future work (its section 7, issue 14),
done and measured, written to ``results/future-work.md``.

Every comparison is a :class:`~penaltyzoo.studies.future_work.parts.Comparison` of a topic's
module, listed in :mod:`~penaltyzoo.studies.future_work.comparisons`; this module trains
the union of their configs under the same seeds through
:func:`penaltyzoo.train.experiment.run_jobs` (one folder per config and seed under ``--runs``,
so the command resumes and a second call only rewrites the report), runs each comparison's
scripted measurement, measures the oracle keeper as the physical limit, and writes every
comparison's section, each number and conclusion computed from the runs.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from penaltyzoo.analysis import numbers
from penaltyzoo.core.files import atomic_write_text, json_default
from penaltyzoo.core.provenance import header_lines, provenance, run_commits
from penaltyzoo.studies.future_work.comparisons import comparisons
from penaltyzoo.studies.future_work.held_out import held_out_section
from penaltyzoo.studies.future_work.parts import Comparison, MeasureContext, StudyResults
from penaltyzoo.studies.limits import oracle_limit
from penaltyzoo.studies.seed_sets import check_held_out, seeds_text
from penaltyzoo.train.config import load_config
from penaltyzoo.train.experiment import aggregate, run_jobs

__all__ = ["comparisons", "reproduce_future"]

LIMIT_TRIALS = 1000          # trials of the oracle's physical limit, noise on and off
REPORT = "future-work.md"


def _config_paths(chosen: Sequence[Comparison], configs_dir: Path) -> dict[str, Path]:
    paths: dict[str, Path] = {}
    for comparison in chosen:
        for name in comparison.configs:
            path = configs_dir / f"{name}.toml"
            if not path.is_file():
                raise FileNotFoundError(f"comparison {comparison.name!r} needs config {path}, "
                                        "which does not exist")
            paths.setdefault(name, path)
    return paths


def _train(paths: dict[str, Path], seeds: list[int], runs: Path, workers: int | None,
           command: str, progress: bool) -> dict[str, dict[int, dict[str, Any]]]:
    """Every config under every seed (resuming what is there): its summaries by seed."""
    jobs = [(str(path), s, str(runs / name / f"seed{s}")) for name, path in paths.items()
            for s in seeds]
    summaries = run_jobs(jobs, workers, command=command, progress=progress,
                         desc="future-work runs")
    by_config: dict[str, dict[int, dict[str, Any]]] = {}
    for (path, seed, _), summary in zip(jobs, summaries, strict=True):
        by_config.setdefault(Path(path).stem, {})[seed] = summary
    return by_config


def _results(paths: dict[str, Path], trained: dict[str, dict[int, dict[str, Any]]],
             seeds: list[int], runs: Path, configs_dir: Path, aggregates: Path) -> StudyResults:
    """What ``seeds``' runs give (their aggregates also written to ``aggregates``)."""
    by_config = {name: [by_seed[s] for s in seeds] for name, by_seed in trained.items()}
    aggs = {name: aggregate(load_config(path), by_config[name]) for name, path in paths.items()}
    atomic_write_text(aggregates, json.dumps(aggs, indent=2, default=json_default))
    return StudyResults(seeds=seeds, runs=runs, configs_dir=configs_dir, aggs=aggs,
                        by_config=by_config)


def _measure(chosen: Sequence[Comparison], r: StudyResults, workers: int | None,
             progress: bool) -> None:
    context = MeasureContext(seeds=r.seeds, workers=workers, runs=r.runs,
                             configs_dir=r.configs_dir, progress=progress)
    for comparison in chosen:
        if comparison.measure is not None:
            r.measures[comparison.name] = comparison.measure(context)


def answer(chosen: Sequence[Comparison], r: StudyResults) -> list[str]:
    """The report's answer, for its first lines: how many of the comparisons' targets are met,
    and which are not (or not measured)."""
    verdicts = {claim: met for c in chosen if c.targets is not None
                for claim, met in c.targets(r).items()}
    missed = [claim for claim, met in verdicts.items() if met is False]
    unknown = [claim for claim, met in verdicts.items() if met is None]
    met = len(verdicts) - len(missed) - len(unknown)
    lines = [f"- **{met} of {len(verdicts)} targets met** on {seeds_text(r.seeds)} (each "
             "section below says how it was measured)."]
    if missed:
        lines.append("- Not met: " + "; ".join(missed) + ".")
    if unknown:
        lines.append("- Not measured yet: " + "; ".join(unknown) + ".")
    return [*lines, ""]


def _opening(r: StudyResults, command: str, oracle: dict[str, Any]) -> list[str]:
    on = oracle["noise_on"]
    every = [r] + ([r.held_out] if r.held_out else [])
    summaries = [s for x in every for rs in x.by_config.values() for s in rs]
    held = [f"- held-out seeds: {list(r.held_out.seeds)}"] if r.held_out else []
    return ["# The thesis's future work, done and measured", "",
            *header_lines(provenance(command, list(r.seeds))), *held,
            f"- runs: `{r.runs}` (one folder per config and seed; rerunning the command resumes "
            f"them), trained at {run_commits(summaries)}", "",
            "Section 7 of the thesis names the directions it did not try; each section below is "
            "one, trained under the same seeds and measured as in "
            "`results/thesis-reproduction.md`: trials to the promotion criterion (25 saves in a "
            "row) as mean (median, IQR; runs that passed), greedy accuracy over 1000 evaluation "
            "trials against the thesis's [-30, 30] kicker as a mean over seeds with a 95% t "
            "interval. Physics: preset `hfo_code`, noise on.", "",
            f"**Physical limit.** The oracle keeper saves "
            f"{numbers.rate_interval(on['save_rate'], *on['ci95'])} of "
            f"{numbers.count(on['trials'])} shots of the thesis's kicker with noise on, "
            f"{numbers.rate(oracle['noise_off']['save_rate'])} with noise off.", ""]


def reproduce_future(seeds: Sequence[int], runs: Path, out: Path, configs_dir: Path,
                     workers: int | None = None, command: str = "", progress: bool = True,
                     only: Sequence[str] | None = None, held_out: Sequence[int] = ()) -> Path:
    """Train, measure and write ``<out>/future-work.md`` (the module docstring); ``only``
    names the comparisons to run (default: all); ``held_out``: seeds trained and measured as
    well, each comparison reported on them too, beside ``seeds``.  Returns the report's path."""
    seeds, held, chosen = list(seeds), check_held_out(seeds, held_out), comparisons(only)
    paths = _config_paths(chosen, configs_dir)
    runs.mkdir(parents=True, exist_ok=True)
    trained = _train(paths, seeds + held, runs, workers, command, progress)
    r = _results(paths, trained, seeds, runs, configs_dir, runs / "aggregates.json")
    _measure(chosen, r, workers, progress)
    if held:
        r.held_out = _results(paths, trained, held, runs, configs_dir,
                              runs / "aggregates-held-out.json")
        _measure(chosen, r.held_out, workers, progress)
    env = {k: v for k, v in load_config(configs_dir / "beyond-shaped.toml").env.items()
           if k != "keeper_reward"}
    md = _opening(r, command, oracle_limit(env, LIMIT_TRIALS, seeds[0]))
    md[2:2] = answer(chosen, r)                         # under the title: the answer first
    for comparison in chosen:
        md += [f"## {comparison.title}", "", *comparison.section(r), ""]
    md += held_out_section(chosen, r)
    out.mkdir(parents=True, exist_ok=True)
    return atomic_write_text(out / REPORT, "\n".join(md) + "\n")
