"""Writes docs/envs/*.md, one page per environment and scenario, each with a GIF the package
renders (docs/envs/img/*.gif).  The text comes from the code (the env's manual,
penaltyzoo/envs/manual.py, with its tables of the options objects EnvOptions and
ParallelOptions; the Parallel API's and the Gymnasium views' docstrings and the views'
signatures; each scenario's arguments), so rerun this after changing them
(tests/test_docs.py fails while a committed page differs from what it writes):

    python docs/make_pages.py            # needs the render extra (pygame-ce, Pillow)
    python docs/make_pages.py --no-gifs  # the pages only, linking the GIFs already rendered
"""

from __future__ import annotations

import argparse
import inspect
import re
from pathlib import Path

import gymnasium as gym
import numpy as np

import penaltyzoo
from penaltyzoo import KEEPER, KICKER, build_agent
from penaltyzoo.envs import parallel as parallel_module
from penaltyzoo.envs import scenarios as scenarios_module
from penaltyzoo.envs.manual import MANUAL
from penaltyzoo.envs.scenarios import SCENARIO_REGISTRY, SCENARIOS, scenario_env
from penaltyzoo.play import gym_views
from penaltyzoo.play.frames import play_frames, save_frames

OUT = Path(__file__).resolve().parent / "envs"
SEED = 0
TRIALS = 3
COMMAND = "python docs/make_pages.py"


BORDER = re.compile(r"=+( +=+)+")


def rst_to_markdown(text: str) -> str:
    """The docstrings' reStructuredText, as far as they use it, in Markdown: section titles,
    simple tables (as Markdown tables), literals and bullets."""
    lines = text.strip("\n").splitlines()
    out: list[str] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        if re.fullmatch(r"-{3,}", nxt) and line.strip():
            out += [f"## {line.strip()}", ""]
            i += 2
            continue
        if BORDER.fullmatch(line.strip()):
            end = _table_end(lines, i)
            out += simple_table(lines[i:end + 1])
            i = end + 1
            continue
        out.append(_inline(line))
        i += 1
    return "\n".join(out) + "\n"


def _inline(line: str) -> str:
    return re.sub(r":(mod|func|class|data|meth):", "", line.replace("``", "`"))


def _table_end(lines: list[str], i: int) -> int:
    """The index of the closing border of the simple table that opens at ``i``: the border
    followed by a blank line or the end (a header rule is followed by more rows)."""
    for j in range(i + 1, len(lines)):
        after = lines[j + 1] if j + 1 < len(lines) else ""
        if BORDER.fullmatch(lines[j].strip()) and not after.strip():
            return j
    raise ValueError(f"a simple table opened at line {i + 1} is never closed")


def _cell(text: str) -> str:
    """A table cell's text with its pipes escaped outside code spans (mkdocs's Markdown keeps a
    code span's pipes, and would show an escape inside one)."""
    parts = text.split("`")
    return "`".join(p if k % 2 else p.replace("|", "\\|") for k, p in enumerate(parts))


def simple_table(block: list[str]) -> list[str]:
    """An RST simple table (its border lines included) as Markdown table lines: the columns are
    the border's runs of ``=``; a row whose first cell is blank continues the row above; a
    table without a header rule gets an empty header."""
    spans = [m.span() for m in re.finditer(r"=+", block[0])]
    rows: list[list[str]] = []
    header: list[str] | None = None
    for n, line in enumerate(block[1:], start=1):
        if BORDER.fullmatch(line.strip()):
            if header is None and rows and n < len(block) - 1:
                header, rows = rows[0], []
            continue
        cells = [line[a:b if k + 1 < len(spans) else None].strip()
                 for k, (a, b) in enumerate(spans)]
        if rows and not cells[0]:
            rows[-1] = [f"{old} {new}".strip() for old, new in zip(rows[-1], cells, strict=True)]
        else:
            rows.append(cells)
    head = header or [""] * len(spans)

    def row(cells: list[str]) -> str:
        return "| " + " | ".join(_cell(_inline(c)) for c in cells) + " |"

    return [row(head), "|" + "---|" * len(spans), *map(row, rows)]


def _gif(frames: list[list[np.ndarray]], name: str, fps: int) -> str:
    path = save_frames(frames, OUT / "img" / f"{name}.gif", fps=fps)
    return f"![{name}](img/{path.name})"


def gif_aec(env_kwargs: dict, name: str, kicker: str = "spread") -> str:
    env = penaltyzoo.raw_env(render_mode="rgb_array", **env_kwargs)
    keeper = build_agent("oracle", "keeper", env, 0)
    shooter = build_agent(kicker, "kicker", env, 0)
    frames, _ = play_frames(env, keeper, shooter, TRIALS, SEED)
    return _gif(frames, name, env.metadata["render_fps"])


def gif_parallel(env_kwargs: dict, name: str) -> str:
    """Both agents every cycle, each drawing uniformly among its valid actions."""
    env = penaltyzoo.parallel_env(render_mode="rgb_array", **env_kwargs)
    rng = np.random.default_rng(SEED)
    frames = []
    for t in range(TRIALS):
        _, infos = env.reset(seed=SEED + t)
        trial = [env.render()]
        while env.agents:
            acts = {a: int(rng.choice(np.flatnonzero(infos[a]["action_mask"])))
                    for a in env.agents}
            _, _, _, _, infos = env.step(acts)
            trial.append(env.render())
        frames.append(trial)
    return _gif(frames, name, env.metadata["render_fps"])


def gif_keeper_view(name: str) -> str:
    env = gym.make("penaltyzoo/Keeper-v0", render_mode="rgb_array")
    frames = []
    for t in range(TRIALS):
        env.reset(seed=SEED + t)
        trial, done = [env.render()], False
        while not done:
            *_, terminated, truncated, _ = env.step(env.action_space.sample())
            trial.append(env.render())
            done = terminated or truncated
        frames.append(trial)
    return _gif(frames, name, 10)


def _spaces(env_kwargs: dict) -> str:
    env = penaltyzoo.raw_env(**env_kwargs)
    rows = ["| agent | observation space | action space |", "|---|---|---|"]
    for agent in (KICKER, KEEPER):
        rows.append(f"| `{agent}` | `{env.observation_space(agent)}` | "
                    f"`{env.action_space(agent)}` |")
    return "\n".join(rows)


def _page(title: str, body: str, image: str) -> str:
    return (f"# {title}\n\n<!-- generated by {COMMAND}; edit the docstrings, not this page -->"
            f"\n\n{image}\n\n{body}")


def _existing_gif(make, *args) -> str:
    """--no-gifs: link the GIF an earlier run rendered (its name is the last argument)."""
    name = args[-1]
    return f"![{name}](img/{name}.gif)" if (OUT / "img" / f"{name}.gif").is_file() else ""


# what each argument of the Gymnasium views sets; their defaults are read from the classes, and
# an argument missing here fails the page's generation (so it cannot go stale unnoticed)
VIEW_ARGUMENTS = {
    "kicker": "the fixed kicker's spec (a name, `module:Class`...)",
    "kicker_kwargs": "its keyword arguments",
    "keeper": "the fixed keeper's spec, played greedy",
    "keeper_kwargs": "its keyword arguments",
    "render_mode": "`human`, `rgb_array`",
}


def view_arguments() -> str:
    """The Gymnasium views' arguments as a Markdown table, from their signatures."""
    seen: dict[str, tuple[list[str], object]] = {}
    for view in (gym_views.KeeperEnv, gym_views.KickerEnv):
        for p in inspect.signature(view.__init__).parameters.values():
            if p.name == "self" or p.kind is p.VAR_KEYWORD:
                continue
            if p.name not in VIEW_ARGUMENTS:
                raise KeyError(f"{view.__name__}'s argument {p.name!r} is not described in "
                               "docs/make_pages.py's VIEW_ARGUMENTS")
            seen.setdefault(p.name, ([], p.default))[0].append(view.__name__)
    names = {"KeeperEnv": "Keeper-v0", "KickerEnv": "Kicker-v0"}
    rows = ["| argument | view | default | what it sets |", "|---|---|---|---|"]
    # the arguments of one view first, then those both take
    for name, (views, default) in sorted(seen.items(), key=lambda kv: len(kv[1][0])):
        where = "both" if len(views) == 2 else names[views[0]]
        rows.append(f"| `{name}` | {where} | `{default!r}` | {VIEW_ARGUMENTS[name]} |")
    rows.append("| every env option | both | | [Penalty-v0's](penalty-v0.md#arguments), not "
                "`kicker_may_wait` |")
    return "\n".join(rows)


GYM_VIEWS = """

`Keeper-v0`'s observation and action spaces are `keeper_0`'s above, `Kicker-v0`'s are
`kicker_0`'s; an option that changes them (`keeper_observation`, `keeper_actions`,
`kicker_actions`...) changes the view's alike.

## Arguments

{ARGUMENTS}

`gym.make_vec("penaltyzoo/Keeper-v0", num_envs=N, vectorization_mode="vector_entry_point")`
gives the same views as Gymnasium `VectorEnv`s on the batched engine
(`penaltyzoo.play.vector_views`).
"""


def pages(gifs: bool = False) -> dict[str, str]:
    """Every env page's text by file name (``gifs``: render the GIFs anew, else link those
    already rendered); tests/test_docs.py checks the committed pages against it."""
    image = (lambda make, *a: make(*a)) if gifs else _existing_gif
    out = {"penalty-v0": _page(
        "Penalty-v0 (AEC and Parallel)",
        rst_to_markdown(MANUAL) + "\n## The spaces, by default\n\n" + _spaces({})
        + "\n\n## The Parallel API\n\n" + rst_to_markdown(parallel_module.__doc__ or ""),
        image(gif_aec, {}, "penalty-v0") + "\n\n"
        + image(gif_parallel, {"kicker_actions": "aim", "run_up_cycles": 3,
                               "kicker_may_wait": True}, "penalty-v0-parallel"))}
    out["keeper-v0"] = _page(
        "Keeper-v0 and Kicker-v0 (Gymnasium)",
        rst_to_markdown(gym_views.__doc__ or "") + "\n" + _spaces({})
        + GYM_VIEWS.replace("{ARGUMENTS}", view_arguments()),
        image(gif_keeper_view, "keeper-v0"))
    for scenario in SCENARIO_REGISTRY.names():
        kwargs = scenario_env(scenario)
        args = "\n".join(f"- `{k} = {v!r}`" for k, v in kwargs.items())
        about = scenarios_module.__doc__ if scenario in SCENARIOS else ""
        body = (f"`penaltyzoo.env(**scenario_env({scenario!r}))`, or `scenario = "
                f"\"{scenario}\"` in a league config.  Its arguments:\n\n{args}\n\n"
                f"{_spaces(kwargs)}\n\n" + rst_to_markdown(about or ""))
        out[f"scenario-{scenario}"] = _page(f"Scenario: {scenario}", body,
                                            image(gif_aec, kwargs, f"scenario-{scenario}"))
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-gifs", action="store_true", help="the pages only")
    gifs = not parser.parse_args(argv).no_gifs
    (OUT / "img").mkdir(parents=True, exist_ok=True)
    for name, text in pages(gifs).items():
        (OUT / f"{name}.md").write_text(text, encoding="utf-8")
        print(f"wrote {OUT / (name + '.md')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
