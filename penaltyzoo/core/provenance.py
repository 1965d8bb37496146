"""Where a result came from: the command, the seeds and the commit that produced it."""

from __future__ import annotations

import datetime as _dt
import platform
import subprocess
import sys
from pathlib import Path
from typing import Any

from penaltyzoo.core.version import __version__


def git_commit(cwd: str | Path | None = None) -> tuple[str, bool]:
    """(commit, dirty) of the checkout holding the package, or ("unknown", False) outside git."""
    where = Path(cwd) if cwd else Path(__file__).resolve().parent
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=where, capture_output=True,
                                text=True, check=True, timeout=10).stdout.strip()
        dirty = bool(subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                                    cwd=where, capture_output=True, text=True, check=True,
                                    timeout=10).stdout.strip())
        return commit, dirty
    except (OSError, subprocess.SubprocessError):
        return "unknown", False


def provenance(command: str = "", seed: int | list[int] | None = None) -> dict[str, Any]:
    commit, dirty = git_commit()
    return {
        "command": command or " ".join(["penaltyzoo", *sys.argv[1:]]),
        "seed": seed,
        "commit": commit,
        "dirty": dirty,
        "penaltyzoo": __version__,
        "python": platform.python_version(),
        "created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
    }


def header_lines(prov: dict[str, Any]) -> list[str]:
    """Markdown lines naming the command, seeds and commit of a report."""
    dirty = " (with uncommitted changes)" if prov.get("dirty") else ""
    return [f"- command: `{prov.get('command')}`", f"- seeds: {prov.get('seed')}",
            f"- commit: `{prov.get('commit')}`{dirty}", f"- created: {prov.get('created')}"]


def run_commits(summaries: list[dict[str, Any]]) -> str:
    """The commits a set of runs were trained at, with their counts (a resumed study may hold
    runs from several)."""
    counts: dict[str, int] = {}
    for s in summaries:
        prov = s.get("provenance", {})
        key = str(prov.get("commit", "unknown"))[:12] + (" (dirty)" if prov.get("dirty") else "")
        counts[key] = counts.get(key, 0) + 1
    return ", ".join(f"`{c}` ({n} runs)" for c, n in sorted(counts.items()))
