"""Golden outputs: what the package computes on a fixed set of seeded commands, kept so that a
change meant to alter nothing (a refactor) can be shown to alter nothing.

    python tests/golden/record.py            # re-record tests/golden/data/ (say why in the commit)

Only the command line and the files a run writes are used, never the package's internals, so
the same script runs on any version of the package.  ``tests/test_golden.py`` runs it again into
a temporary folder and compares every field.  What depends on the clock or the checkout (wall
times, provenance, run-folder paths) is left out; everything else must match bit for bit.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pandas as pd

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "data"
CLI = "import sys; from penaltyzoo.cli import main; sys.exit(main())"

# summary keys that name the clock or the checkout, not the computation
_VOLATILE = {"wall_seconds", "provenance", "run_dir", "created", "command"}


# numpy's OpenBLAS picks its matrix kernels by CPU, and kernels that sum in another order give
# other float32 roundings, on which a training run's later trials diverge: these goldens, taken
# where OpenBLAS ran its Haswell (AVX2) kernels, differed on an AVX-512 machine (SkylakeX
# kernels) in 4 of 10 checks and matched again with the kernels pinned.  Pinned here, the
# goldens compare the package's code, not the machine's CPU.
KERNELS = {"OPENBLAS_CORETYPE": "Haswell"}


def cli(*args: str, cwd: Path) -> str:
    """Run ``penaltyzoo ARGS`` in a fresh interpreter, with the :data:`KERNELS` pinned; its
    standard output."""
    done = subprocess.run([sys.executable, "-c", CLI, *args], cwd=cwd, capture_output=True,
                          text=True, timeout=1800, env={**os.environ, **KERNELS})
    if done.returncode != 0:
        raise RuntimeError(f"penaltyzoo {' '.join(args)} failed ({done.returncode}):\n"
                           f"{done.stdout}\n{done.stderr}")
    return done.stdout


def records(run_dir: Path) -> pd.DataFrame:
    """Every trial record a run folder holds, in trial order (its Parquet parts, read
    directly)."""
    parts = sorted((run_dir / "records").glob("part-*.parquet"))
    df = pd.concat([pd.read_parquet(p) for p in parts], ignore_index=True)
    sort = [c for c in ("trial", "generation", "match", "seed") if c in df.columns]
    return df.sort_values(sort, kind="stable").reset_index(drop=True)


def strip(value: Any) -> Any:
    """A summary without the keys that depend on the clock or the checkout."""
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in _VOLATILE}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def report_tables(text: str) -> str:
    """A markdown report without its provenance lines and without wall-time columns."""
    out, drop = [], []
    for line in text.splitlines():
        if re.match(r"- (command|commit|created|runs):", line):
            continue
        if line.startswith("|"):
            cells = line.strip().strip("|").split("|")
            if not set(line.replace("|", "").strip()) <= set("-"):
                if any("wall" in c for c in cells):
                    drop = [i for i, c in enumerate(cells) if "wall" in c]
            cells = [c for i, c in enumerate(cells) if i not in drop]
            line = "|" + "|".join(cells) + "|"
        else:
            drop = []
        out.append(line)
    return "\n".join(out) + "\n"


def produce(work: Path) -> dict[str, Any]:
    """Run every golden command in ``work``; name -> DataFrame, dict or text."""
    work.mkdir(parents=True, exist_ok=True)
    out: dict[str, Any] = {}
    for name in ("beyond-shaped", "thesis-sparse-curriculum"):
        run = work / name
        cli("train", str(ROOT / "configs" / f"{name}.toml"), "--seed", "1", "--max-trials",
            "500", "--out", str(run), "--no-progress", cwd=work)
        out[f"train-{name}"] = records(run)
        out[f"train-{name}-summary"] = strip(json.loads((run / "summary.json").read_text()))

    stdout = cli("eval", "--keeper", str(work / "beyond-shaped"), "--kicker", "spread",
                 "--trials", "300", "--seed", "3", "--out", str(work / "eval"), "--no-progress",
                 cwd=work)
    out["eval"] = records(work / "eval")
    out["eval-stdout"] = stdout.replace(str(work), "WORK")

    # the league-small config as it stood when the records were made (configs/ moves on)
    league_cfg = (Path(__file__).parent / "league-small.toml").read_text()
    league_cfg = re.sub(r"(?m)^generations = \d+", "generations = 2", league_cfg)
    (work / "league-golden.toml").write_text(league_cfg)
    cli("league", str(work / "league-golden.toml"), "--out", str(work / "league"),
        "--backend", "serial", "--no-progress", cwd=work)
    out["league"] = records(work / "league")
    out["league-summary"] = strip(json.loads((work / "league" / "summary.json").read_text()))

    cli("reproduce", "thesis", "--seeds", "1", "--no-sb3", "--no-ablations", "--runs",
        str(work / "reproduce-runs"), "--out", str(work / "reproduce"), "--configs",
        str(ROOT / "configs"), "--workers", "2", "--no-progress", cwd=work)
    out["reproduce"] = report_tables((work / "reproduce" / "thesis-reproduction.md").read_text())
    return out


def save(outputs: dict[str, Any], where: Path) -> None:
    where.mkdir(parents=True, exist_ok=True)
    for name, value in outputs.items():
        if isinstance(value, pd.DataFrame):
            value.to_parquet(where / f"{name}.parquet", index=False)
        elif isinstance(value, dict):
            (where / f"{name}.json").write_text(json.dumps(value, indent=1, sort_keys=True))
        else:
            (where / f"{name}.txt").write_text(value)


def load(where: Path) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for path in sorted(where.iterdir()):
        if path.suffix == ".parquet":
            out[path.stem] = pd.read_parquet(path)
        elif path.suffix == ".json":
            out[path.stem] = json.loads(path.read_text())
        elif path.suffix == ".txt":
            out[path.stem] = path.read_text()
    return out


if __name__ == "__main__":
    import tempfile

    with tempfile.TemporaryDirectory(prefix="penaltyzoo-golden-") as tmp:
        save(produce(Path(tmp)), DATA)
    print(f"golden outputs written to {DATA}")
