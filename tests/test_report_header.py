"""A results header is read back and refused when its report or its runs were not made at one
clean commit (issue 27).  The headers here are synthetic, written by the same functions the
studies write theirs with."""

from __future__ import annotations

import pytest

from penaltyzoo.core.provenance import header_lines, run_commits
from penaltyzoo.core.report_header import check_header, header_problems, read_header

HEAD = "3c01fd81b8b538876ecfdda914a94240d76a0c18"
OTHER = "861a938ddb28ebdab3bc5b10a5a78725f59a1e57"


def _report(commit: str = HEAD, dirty: bool = False, runs: list[tuple[str, bool]] | None = None
            ) -> str:
    prov = {"command": "penaltyzoo reproduce thesis --seeds 10", "seed": [1, 2], "commit": commit,
            "dirty": dirty, "created": "2026-12-22T10:00:00+00:00"}
    lines = ["# A study", "", *header_lines(prov)]
    if runs is not None:
        summaries = [{"provenance": {"commit": c, "dirty": d}} for c, d in runs]
        lines.append(f"- runs: `runs/x` (one folder per config and seed), trained at "
                     f"{run_commits(summaries)}")
    return "\n".join([*lines, "", "Body text.", "- a bullet that is not the header: `x`"])


def test_a_clean_header_whose_runs_share_its_commit_passes():
    text = _report(runs=[(HEAD, False)] * 3)
    header = check_header(text, expected_commit=HEAD[:12])
    assert header.command == "penaltyzoo reproduce thesis --seeds 10"
    assert header.commit == HEAD and not header.dirty
    assert [(r.commit, r.dirty, r.runs) for r in header.run_commits] == [(HEAD[:12], False, 3)]
    assert check_header(_report()).seeds == "[1, 2]"        # a report without runs (league)


def test_a_report_written_from_a_dirty_tree_is_refused():
    with pytest.raises(ValueError, match="with uncommitted changes"):
        check_header(_report(dirty=True, runs=[(HEAD, False)]))


def test_runs_trained_from_a_dirty_tree_are_refused():
    problems = header_problems(read_header(_report(runs=[(HEAD, False), (HEAD, True)])))
    assert problems == [f"1 run was trained at {HEAD[:12]} with uncommitted changes"]


def test_runs_trained_at_another_commit_are_refused():
    text = _report(runs=[(HEAD, False), (OTHER, False), (OTHER, False)])
    with pytest.raises(ValueError, match=f"2 runs were trained at {OTHER[:12]}, not at the "
                                         f"report's commit {HEAD[:12]}"):
        check_header(text)


def test_a_report_made_at_another_commit_than_the_expected_one_is_refused():
    assert header_problems(read_header(_report(OTHER)), expected_commit=HEAD) == [
        f"the report was written at {OTHER[:12]}, not at {HEAD[:12]}"]


def test_a_header_without_a_commit_is_refused():
    assert header_problems(read_header("# A study\n\nNo header at all.\n")) == [
        "the header names no commit"]
    assert "outside a git checkout" in header_problems(read_header(_report("unknown")))[0]


def test_the_header_is_found_under_the_answer_a_report_opens_with():
    text = _report(runs=[(HEAD, False)] * 2).replace(
        "# A study\n", "# A study\n\n- Not met: the target: 3 of 4\n- Targets: 1 of 2 met\n")
    header = check_header(text, expected_commit=HEAD[:12])
    assert header.command == "penaltyzoo reproduce thesis --seeds 10"
    assert [(r.commit, r.runs) for r in header.run_commits] == [(HEAD[:12], 2)]
