"""Probes of P-DQN keeper checkpoints (docs/notes/pdqn-collapse.md).

    python docs/notes/pdqn_probe.py actor  CONFIG SNAPDIR...   # powers, Q-values, gradients
    python docs/notes/pdqn_probe.py greedy CONFIG SNAPDIR...   # greedy, and every power at 100
    python docs/notes/pdqn_probe.py noise  CONFIG CKPT         # greedy vs training noise

SNAPDIR holds ``keeper-XXXXXXXX.ckpt`` copies of one run's checkpoints.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path
from typing import Any

import numpy as np
import torch

from penaltyzoo.envs.aec import raw_env
from penaltyzoo.play.agent import build_agent
from penaltyzoo.play.match import Match
from penaltyzoo.train.config import load_config


def keeper(cfg: Any, env: Any, ckpt: Path) -> Any:
    k = build_agent(cfg.keeper.spec, "keeper", env, 0, **cfg.keeper.args)
    k.load(ckpt)
    return k


def actor_row(k: Any) -> str:
    """Saturation, greedy power, Q and the cross/own gradient ratio on 2,000 replay states."""
    obs_all = torch.from_numpy(k.replay.data["obs"][: k.replay.size])
    obs = obs_all[np.random.default_rng(0).integers(len(obs_all), size=2000)]
    x = k.param_net(obs).detach().requires_grad_(True)
    q = k.q_values(obs, x)
    g = q.argmax(1)
    power = (x.gather(1, g[:, None]).squeeze(1) + 1) / 2 * k.max_power
    jac = torch.stack([torch.autograd.grad(q[:, i].sum(), x, retain_graph=True)[0]
                       for i in range(q.shape[1])], 1).abs().mean(0)     # [Q_k, x_j]
    n = len(jac)
    own = jac.diagonal().mean().item()
    cross = (jac.sum() - jac.diagonal().sum()).item() / (n * n - n)
    used = np.bincount(g.numpy(), minlength=n) / len(g)
    q = q.detach()
    return (f"sat+ {(x > 0.99).float().mean():.2f} sat- {(x < -0.99).float().mean():.2f} "
            f"power {power.mean():5.1f} Qmax {q.max(1).values.mean():6.3f} "
            f"dirs {' '.join(f'{u:.2f}' for u in used)} cross/own {cross / max(own, 1e-9):.2f}")


def save_rate(k: Any, env: Any, trials: int, maxpower: bool = False) -> float:
    if maxpower:
        k.param_net = lambda o: torch.ones(o.shape[:-1] + (len(k.directions),))
    kicker = build_agent("spread", "kicker", env, 5, angle_range=[-30, 30], power=100.0)
    match = Match(env, k, kicker)
    return float(np.mean([match.play(seed=100000 + t, learn=False)["outcome"] == "save"
                          for t in range(trials)]))


def snapshots(d: str, every: int = 1) -> list[tuple[int, Path]]:
    out = [(int(f.stem.split("-")[1]), f) for f in sorted(Path(d).glob("keeper-*.ckpt"))]
    return [(t, f) for t, f in out if t % every == 0 and t <= 3000]


def main(mode: str, config: str, paths: list[str]) -> None:
    cfg = load_config(config)
    env = raw_env(**cfg.env)
    if mode == "noise":
        for train, label in ((False, "greedy"), (True, "training noise")):
            k = keeper(cfg, env, Path(paths[0]))
            k.train(train)
            print(f"{label}: {save_rate(k, env, 300):.3f}")
        zero_eps = {"epsilon_start": 0.0, "epsilon_end": 0.0}
        k = keeper(cfg, env, Path(paths[0]))
        k.config = dataclasses.replace(k.config, **zero_eps)
        k.train(True)
        print(f"noise on the powers alone: {save_rate(k, env, 300):.3f}")
        return
    for d in paths:
        print("==", d)
        for t, f in snapshots(d, 250 if mode == "actor" else 500):
            k = keeper(cfg, env, f)
            if mode == "actor":
                print(f"{t:5d} {actor_row(k)}", flush=True)
            else:
                forced = keeper(cfg, env, f)
                k.train(False)
                forced.train(False)
                print(f"{t:5d} greedy {save_rate(k, env, 200):.2f} every power 100 "
                      f"{save_rate(forced, env, 200, True):.2f}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3:])
