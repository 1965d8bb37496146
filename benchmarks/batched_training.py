"""The batched training config beside the scalar one, in the same run: wall time and accuracy
per seed of ``configs/beyond-batched.toml`` against ``configs/beyond-shaped.toml``.

Each seed trains both, back to back (so that both meet the same load on a shared machine), each
in a process of its own (``penaltyzoo train``), and prints the run's ``wall_seconds`` (its
training and evaluation, as the reports count it), the process's wall time (start-up
included), its CPU time and the final accuracy; then the ratios of the medians.  Target: a
ratio of at most 1 (no more wall time per seed) and every seed's accuracy within 1 point of the
oracle keeper's.

    python benchmarks/batched_training.py --seeds 1-10 --runs /tmp/batched-bench
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = {"scalar": ROOT / "configs" / "beyond-shaped.toml",
           "batched": ROOT / "configs" / "beyond-batched.toml"}


def train(config: Path, seed: int, out: Path) -> dict[str, float]:
    """One run in a process of its own: its summary's numbers and the process's times."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import sys; from penaltyzoo.cli.main import main; "
                    "sys.exit(main())", "train", str(config), "--seed", str(seed), "--out",
                    str(out), "--no-progress", "--no-tensorboard"], check=True,
                   stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    summary = json.loads((out / "summary.json").read_text())
    return {"accuracy": summary["evaluation"]["save_rate"], "wall": summary["wall_seconds"],
            "process": wall, "cpu": (after.ru_utime + after.ru_stime)
            - (before.ru_utime + before.ru_stime)}


def seed_range(text: str) -> list[int]:
    first, _, last = text.partition("-")
    return list(range(int(first), int(last or first) + 1))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="1-3", help="a range, e.g. 1-10 (default 1-3)")
    parser.add_argument("--runs", type=Path, required=True, help="a folder for the run folders")
    args = parser.parse_args()
    rows: dict[str, list[dict[str, float]]] = {name: [] for name in CONFIGS}
    for seed in seed_range(args.seeds):
        for name, config in CONFIGS.items():
            out = args.runs / f"{name}-seed{seed}"
            if (out / "summary.json").exists():
                raise SystemExit(f"{out} holds a finished run: choose another --runs")
            r = train(config, seed, out)
            rows[name].append(r)
            print(f"seed {seed:3d} {name:8s} accuracy {r['accuracy']:.3f}  wall_seconds "
                  f"{r['wall']:6.2f}  process {r['process']:6.2f}  cpu {r['cpu']:6.2f}  "
                  f"load {os.getloadavg()[0]:.1f}", flush=True)
    for key in ("wall", "process", "cpu"):
        med = {name: statistics.median(r[key] for r in rs) for name, rs in rows.items()}
        print(f"median {key}: scalar {med['scalar']:.2f}, batched {med['batched']:.2f}, "
              f"ratio {med['batched'] / med['scalar']:.2f}")
    for name, rs in rows.items():
        acc = [r["accuracy"] for r in rs]
        print(f"{name}: accuracy median {statistics.median(acc):.4f}, min {min(acc):.3f}")


if __name__ == "__main__":
    main()
