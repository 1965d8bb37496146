"""A report's provenance header read back and judged: a result counts only when one clean commit
made it and trained every run it reports.

The header is what :func:`penaltyzoo.core.provenance.header_lines` writes at the top of every
file in ``results/`` (``- command:``, ``- seeds:``, ``- commit:``, ``- created:``), with the
studies' ``- runs: ... trained at `<commit>` (N runs), `<commit> (dirty)` (M runs)`` line
(:func:`~penaltyzoo.core.provenance.run_commits`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

_BULLET = re.compile(r"^- (\w[\w -]*?): (.*)$")
_COMMIT = re.compile(r"^`([^`]+)`( \(with uncommitted changes\))?$")
_RUN_COMMIT = re.compile(r"`([^` ]+)( \(dirty\))?` \((\d+) runs?\)")


@dataclass(frozen=True)
class RunCommit:
    """The commit some of a report's runs were trained at (12 hex digits, as written)."""

    commit: str
    dirty: bool
    runs: int


@dataclass(frozen=True)
class ReportHeader:
    """What a report's header says; ``fields`` keeps every bullet as written."""

    command: str | None
    seeds: str | None
    commit: str | None
    dirty: bool
    run_commits: tuple[RunCommit, ...] = ()
    fields: dict[str, str] = field(default_factory=dict)


def read_header(text: str) -> ReportHeader:
    """The header of a report's Markdown ``text``: the ``- key: value`` bullets from its
    ``- command:`` line (a report opens with its answer, then this header), or else those that
    follow its title, up to the first line that is not one."""
    fields: dict[str, str] = {}
    lines = text.splitlines()
    start = next((i for i, line in enumerate(lines) if line.startswith("- command: ")),
                 1 if lines and lines[0].startswith("#") else 0)
    for line in lines[start:]:
        if not line.strip() and not fields:
            continue
        m = _BULLET.match(line)
        if not m:
            break
        fields[m.group(1)] = m.group(2)
    commit, dirty = None, False
    if (m := _COMMIT.match(fields.get("commit", ""))) is not None:
        commit, dirty = m.group(1), bool(m.group(2))
    runs = tuple(RunCommit(c, bool(d), int(n))
                 for c, d, n in _RUN_COMMIT.findall(fields.get("runs", "").rpartition(
                     "trained at ")[2]))
    command = fields.get("command", "").strip("`") or None
    return ReportHeader(command=command, seeds=fields.get("seeds"), commit=commit, dirty=dirty,
                        run_commits=runs, fields=fields)


def _same_commit(a: str, b: str) -> bool:
    """Two spellings of one commit: one is a prefix of the other (a run's is 12 digits)."""
    return len(min(a, b, key=len)) >= 7 and (a.startswith(b) or b.startswith(a))


def header_problems(header: ReportHeader, expected_commit: str | None = None) -> list[str]:
    """Why the report of ``header`` is not reproducible from one clean commit (empty: it is):
    no commit, uncommitted changes, runs trained from a dirty tree or at another commit than the
    report's, and (``expected_commit``) a report made at another commit than that one."""
    if header.commit is None:
        return ["the header names no commit"]
    if header.commit == "unknown":
        return ["the report was written outside a git checkout (commit unknown)"]
    problems = []
    if header.dirty:
        problems.append(f"the report was written at {header.commit[:12]} with uncommitted "
                        "changes")
    if expected_commit and not _same_commit(header.commit, expected_commit):
        problems.append(f"the report was written at {header.commit[:12]}, not at "
                        f"{expected_commit[:12]}")
    for rc in header.run_commits:
        runs = f"{rc.runs} run{'' if rc.runs == 1 else 's'} {'was' if rc.runs == 1 else 'were'}"
        if rc.dirty:
            problems.append(f"{runs} trained at {rc.commit} with uncommitted "
                            "changes")
        elif not _same_commit(rc.commit, header.commit):
            problems.append(f"{runs} trained at {rc.commit}, not at the report's "
                            f"commit {header.commit[:12]}")
    return problems


def check_header(text: str, expected_commit: str | None = None) -> ReportHeader:
    """The header of ``text`` if it passes :func:`header_problems`; otherwise ``ValueError``
    naming every problem."""
    header = read_header(text)
    problems = header_problems(header, expected_commit)
    if problems:
        raise ValueError("not reproducible from one clean commit: " + "; ".join(problems))
    return header
