"""How fast does a league play, with 1 and with 2 local worker processes?

Two workloads, each timed with a warmed-up pool (process start-up is paid once per league and
is not what scales):

a. evaluation: independent matches between frozen players (the oracle against each shot of the
   contested scenario): what the payoff matrix costs, and the part that parallelises perfectly;
b. league: whole generations of a league config (default ``configs/league-small.toml``, cut to
   ``--generations``): learners' tasks (one per learner, played while it learns) and the
   evaluations of new pairs.  A generation ends when its slowest task ends, so the speed-up is
   bounded by the biggest learner's share of the work (Amdahl).  Its wall time is broken down
   by phase (``League.phase_seconds``): planning, the tasks on the backend (what parallelises),
   applying results and snapshots, and committing state.json and the summary (serial).

Every figure is matches per second; the ratio is 2 workers over 1.  On a loaded machine wall
time says little, so (b) is also measured in CPU time (:mod:`league_task_times`): every task's
CPU seconds in its worker, the coordinator's own (serial), the pickling of the payloads; the CPU
efficiency (CPU seconds per match with 1 worker over with 2: below 1 where 2 workers do extra
work), and, from the 1-worker run's task times, the speed-up 2 workers give on an idle machine
(the tasks dealt out in order to the first free worker, as the pool does) with what bounds it
(the biggest task of a generation, the serial coordinator).  Both runs of (b) give the
same league (checked), as they must.  With ``--repeat N`` each figure is the median of N runs,
the worker counts alternating (a shared machine's load and clock drift hit both alike).

    python benchmarks/league_speed.py --generations 3
    python benchmarks/league_speed.py --config configs/league.toml --generations 3 --repeat 3
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

from league_task_times import TimedBackend, biggest_tasks, task_profile

from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.run.config import load_league_config
from penaltyzoo.league.run.coordinator import League
from penaltyzoo.league.workers.backends import LocalBackend
from penaltyzoo.league.workers.tasks import AgentPayload, MatchPlan, Task, run_task
from penaltyzoo.play.records import read_records

ROOT = Path(__file__).resolve().parents[1]
GENERATION_PHASES = ("plan", "tasks", "apply")


def _warm(backend) -> None:
    env = scenario_env("contested")
    oracle = AgentPayload("oracle", "oracle")
    tasks = [Task(f"warm/{i}", env, "keeper", oracle, False,
                  (MatchPlan(0, AgentPayload("spread", "spread"), i, 1),))
             for i in range(backend.workers)]
    backend.map(run_task, tasks)


def eval_workload(backend, matches: int, trials: int) -> float:
    """Matches per second of ``matches`` frozen matches (oracle vs each pure shot in turn)."""
    env = scenario_env("contested")
    shots = raw_env(**env).kicker_action_table
    tasks = []
    for i in range(matches):
        shot = shots[i % len(shots)]
        kicker = AgentPayload(f"shot{i}", "fixed", {"angle": shot.angle, "power": shot.power})
        tasks.append(Task(f"eval/{i}", env, "keeper", AgentPayload("oracle", "oracle"), False,
                          (MatchPlan(i, kicker, 1000 + i, trials),)))
    start = time.perf_counter()
    backend.map(run_task, tasks)
    return matches / (time.perf_counter() - start)


def league_workload(backend, config: Path, generations: int, out: Path
                    ) -> tuple[float, int, dict[str, float]]:
    """Matches per second of a league's generations; returns (rate, matches, wall seconds by
    phase: planning, the tasks on the backend, applying results, committing state, and the
    CPU profile of :func:`league_task_times.task_profile` under ``cpu``)."""
    cfg = load_league_config(config, {"league": {"generations": generations}})
    timed = TimedBackend(backend)
    start, cpu0 = time.perf_counter(), time.process_time()
    league = League(cfg, out, progress=False, backend=timed)
    league.run()
    elapsed = time.perf_counter() - start
    coordinator = time.process_time() - cpu0 - timed.pickle_cpu
    df = read_records(out)
    matches = int(df.groupby(["phase", "match"]).ngroups)
    phases = dict(league.phase_seconds)
    phases["other"] = elapsed - sum(phases.values())
    profile = task_profile(timed.batches, coordinator)
    profile.update(pickle_cpu=timed.pickle_cpu, matches=matches,
                   biggest=biggest_tasks(timed.batches))
    return matches / elapsed, matches, {**phases, "cpu": profile}


def print_cpu(cpu_runs: dict[str, list[dict]]) -> dict[str, float]:
    """The league's CPU figures (medians over the runs) and what bounds its speed-up."""
    med = {w: {k: statistics.median(r[k] for r in rs) for k in
               ("task_cpu", "coordinator_cpu", "pickle_cpu", "predicted_speedup",
                "bound_speedup", "biggest_task_share", "payload_mb", "matches")}
           for w, rs in cpu_runs.items()}
    per = {w: (m["task_cpu"] + m["coordinator_cpu"]) / m["matches"] for w, m in med.items()}
    one = med["1"]
    out = {"cpu_per_match": per, "cpu_efficiency": per["1"] / per["2"], **one}
    print(f"league CPU: tasks {one['task_cpu']:.2f} s, coordinator {one['coordinator_cpu']:.2f} s "
          f"(serial), pickling the payloads {one['pickle_cpu']:.3f} s "
          f"({one['payload_mb']:.1f} MB); CPU s per match 1 worker {per['1']:.4f}, 2 workers "
          f"{per['2']:.4f}: efficiency {out['cpu_efficiency']:.2f}")
    print(f"idle-machine 2-worker speed-up from the 1-worker task times: "
          f"{one['predicted_speedup']:.2f} (perfect packing: {one['bound_speedup']:.2f}); the "
          f"biggest task of each generation is {one['biggest_task_share']:.0%} of the task CPU; "
          "biggest tasks: " + ", ".join(f"{t} {c:.2f} s" for t, c, _ in
                                       cpu_runs["1"][0]["biggest"]))
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "league-small.toml")
    parser.add_argument("--generations", type=int, default=3)
    parser.add_argument("--eval-matches", type=int, default=40)
    parser.add_argument("--eval-trials", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=1)
    args = parser.parse_args(argv)

    runs: dict[str, dict[str, list[float]]] = {"evaluation": {"1": [], "2": []},
                                               "league": {"1": [], "2": []}}
    phase_runs: dict[str, list[dict[str, float]]] = {"1": [], "2": []}
    cpu_runs: dict[str, list[dict]] = {"1": [], "2": []}
    same = True
    with tempfile.TemporaryDirectory(prefix="league-speed-") as tmp:
        for rep in range(args.repeat):
            for workers in (1, 2):
                out = Path(tmp) / f"r{rep}w{workers}"
                with LocalBackend(workers) as backend:
                    _warm(backend)
                    runs["evaluation"][str(workers)].append(eval_workload(
                        backend, args.eval_matches, args.eval_trials))
                    rate, matches, phases = league_workload(
                        backend, args.config, args.generations, out)
                    runs["league"][str(workers)].append(rate)
                    cpu_runs[str(workers)].append(phases.pop("cpu"))
                    phase_runs[str(workers)].append(phases)
            a = read_records(Path(tmp) / f"r{rep}w1").drop(columns=["run"])
            b = read_records(Path(tmp) / f"r{rep}w2").drop(columns=["run"])
            same = same and a.equals(b)
    results = {name: {w: statistics.median(v) for w, v in r.items()} for name, r in runs.items()}
    phases = {w: {k: statistics.median(p[k] for p in ps) for k in ps[0]}
              for w, ps in phase_runs.items()}
    for r in results.values():
        r["ratio"] = r["2"] / r["1"]
    print(f"{'workload':<12}{'1 worker':>12}{'2 workers':>12}{'ratio':>8}   (matches/s)")
    for name, r in results.items():
        print(f"{name:<12}{r['1']:>12.2f}{r['2']:>12.2f}{r['ratio']:>8.2f}")
    print(f"{'league phase':<12}{'1 worker':>12}{'2 workers':>12}{'ratio':>8}   (seconds)")
    for phase in phases["1"]:
        one, two = phases["1"][phase], phases["2"][phase]
        print(f"{phase:<12}{one:>12.2f}{two:>12.2f}{one / two if two else math.nan:>8.2f}")
    gens = {w: sum(phases[w][k] for k in GENERATION_PHASES) for w in ("1", "2")}
    print(f"{'generations':<12}{gens['1']:>12.2f}{gens['2']:>12.2f}{gens['1'] / gens['2']:>8.2f}"
          f"   (seconds of {' + '.join(GENERATION_PHASES)}: the generations without the "
          "league's closing summary and commits)")
    cpu = print_cpu(cpu_runs)
    print(f"league: {matches} matches over {args.generations} generations of {args.config.name}; "
          f"median of {args.repeat} run(s); same records with 1 and 2 workers: {same}")
    print(json.dumps({"results": results, "runs": runs, "phases": phases, "cpu": cpu,
                      "same_league": same,
                      "python": platform.python_version(), "machine": platform.machine(),
                      "argv": sys.argv[1:]}))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
