"""The players that ``eval`` and ``render`` set against each other: options and construction.

A keeper is a spec (``oracle``, ``dqn``, ``module:Class``...) or a training run's folder, whose
config and latest checkpoint are loaded; a kicker is a spec.  ``KEY=VALUE`` options take JSON
or TOML literals (``angle_range=[-30,30]``), else the plain string.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from penaltyzoo.core import toml
from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.play.agent import Agent, build_agent
from penaltyzoo.train.config import load_config
from penaltyzoo.train.run_folder import RunFolder


def literal(text: str) -> Any:
    """A command-line value: JSON or TOML literal, else the plain string."""
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        pass
    try:
        return toml.loads(f"v = {text}")["v"]
    except toml.TOMLDecodeError:
        return text


def key_values(pairs: Sequence[str] | None, flag: str) -> dict[str, Any]:
    """``KEY=VALUE`` options as keyword arguments."""
    out: dict[str, Any] = {}
    for pair in pairs or []:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise SystemExit(f"{flag} takes KEY=VALUE, got {pair!r}")
        out[key.strip()] = literal(value)
    return out


def add_player_arguments(p: argparse.ArgumentParser, default_kicker: str = "spread") -> None:
    p.add_argument("--keeper", default="oracle",
                   help="a keeper spec (oracle, still, random, dqn, module:Class) or a run folder "
                        "whose trained keeper to load (default: oracle)")
    p.add_argument("--keeper-arg", action="append", metavar="KEY=VALUE",
                   help="keyword argument for the keeper (repeatable)")
    p.add_argument("--checkpoint", type=Path, help="a keeper checkpoint to load")
    p.add_argument("--kicker", default=default_kicker,
                   help=f"a kicker spec (default: {default_kicker})")
    p.add_argument("--kicker-arg", action="append", metavar="KEY=VALUE",
                   help="keyword argument for the kicker (repeatable), e.g. angle_range=[-30,30]")
    p.add_argument("--env", action="append", metavar="KEY=VALUE",
                   help="environment option (repeatable), e.g. preset=spl")
    p.add_argument("--seed", type=int, default=0, help="seed (default 0)")


def players(args: argparse.Namespace, render_mode: str | None = None
            ) -> tuple[raw_env, Agent, Agent]:
    """The env, keeper (greedy) and kicker the options describe."""
    env_kwargs: dict[str, Any] = {}
    keeper_spec, keeper_args = args.keeper, key_values(args.keeper_arg, "--keeper-arg")
    checkpoint = args.checkpoint
    folder = RunFolder(args.keeper)
    if folder.path.is_dir():
        if not folder.config_path.is_file() or not folder.state_path.is_file():
            raise SystemExit(f"{folder.path} is not a penaltyzoo run folder (no config.toml and "
                             "state.json)")
        cfg = load_config(folder.config_path)
        env_kwargs.update(cfg.env)
        keeper_spec, keeper_args = cfg.keeper.spec, {**cfg.keeper.args, **keeper_args}
        state = json.loads(folder.state_path.read_text(encoding="utf-8"))
        if checkpoint is None and state.get("keeper_ckpt"):
            checkpoint = folder.checkpoint(state["keeper_ckpt"])
    env_kwargs.update(key_values(args.env, "--env"))
    env = raw_env(render_mode=render_mode, **env_kwargs)
    keeper = build_agent(keeper_spec, "keeper", env, derive_seed(args.seed, "keeper"),
                         **keeper_args)
    if checkpoint is not None:
        keeper.load(checkpoint)
    keeper.train(False)
    kicker = build_agent(args.kicker, "kicker", env, derive_seed(args.seed, "kicker"),
                         **key_values(args.kicker_arg, "--kicker-arg"))
    return env, keeper, kicker
