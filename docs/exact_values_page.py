"""The page docs/exact-values.md from docs/exact-values.json (docs/make_exact_values.py): each
game's value and both sides' equilibrium strategies, in the penalty literature's words (how
long the keeper waits, which way it goes, how often; where and when the kicker shoots).
Sides are the keeper's: +y, a positive angle, is its left."""

from __future__ import annotations

import re

import numpy as np

CYCLE_MS = 100      # the simulator's cycle (rcssserver's 100 ms)


def _side(ay: float) -> str:
    return "left" if ay > 0 else "right"


def keeper_words(seq: list[int], actions: list[list]) -> str:
    """A blind run-up in words: the cycles it stands, then each dash (power, side)."""
    parts, t = [], 0
    while t < len(seq):
        kind, power, angle = actions[seq[t]]
        run = t
        while run < len(seq) and seq[run] == seq[t]:
            run += 1
        n = run - t
        if power == 0 or kind != "dash":
            parts.append(f"stands {n} cycle{'s' * (n > 1)}")
        else:
            side = _side(np.sin(np.radians(angle)))
            parts.append(f"dashes at {power:g}% power to its {side} for {n} cycle"
                         f"{'s' * (n > 1)}")
        t = run
    words = ", then ".join(parts)
    if not words.startswith("stands"):
        words = "from the start of the run-up " + words
    return words + ", then reacts to the ball (the oracle)"


def _drift(seq: list[int], actions: list[list]) -> float:
    return float(sum(p * np.sin(np.radians(a)) for k, p, a in (actions[i] for i in seq)
                     if k == "dash"))


def keeper_summary(game: dict) -> list[str]:
    """How long the equilibrium keeper waits, which way it ends up going, how often."""
    acts, seqs, x = game["keeper_actions"], game["keepers"], np.asarray(game["x"])
    still = [next((t for t, a in enumerate(s) if acts[a][1] != 0), len(s)) for s in seqs]
    drift = np.array([_drift(s, acts) for s in seqs])
    moves = sum(w for w, c in zip(x, still, strict=True) if c < len(seqs[0]))
    return [f"the keeper moves before the ball in {100 * moves:.0f}% of penalties; it waits "
            f"{float(x @ np.asarray(still)):.1f} cycles on average ({CYCLE_MS} ms each) "
            "before its first dash",
            f"it goes to its left in {100 * x[drift > 0].sum():.0f}%, to its right in "
            f"{100 * x[drift < 0].sum():.0f}%, stays in the centre in "
            f"{100 * x[drift == 0].sum():.0f}%"]


def _pct(m: dict) -> str:
    lo, hi = m["interval"]
    return f"{100 * m['goals'] / m['trials']:.1f}% [{100 * lo:.1f}, {100 * hi:.1f}]"


def _gain_line(name: str, g: list[float]) -> str:
    value, lo, hi = (100 * v for v in g)
    return f"{name}: {value:.1f} points [{lo:.1f}, {hi:.1f}]"


def game_section(name: str, game: dict) -> list[str]:
    g = game["gains"]
    up, low, mix = (100 * g[k][0] for k in ("keeper_best_response", "kicker_best_response",
                                             "mixture_value"))
    lines = [f"## `{name}`", "",
             f"Value: **{mix:.1f}%** saves [{100 * g['mixture_value'][1]:.1f}, "
             f"{100 * g['mixture_value'][2]:.1f}], the equilibrium keeper against the "
             f"equilibrium kicker on {game['counts']['mixture_value'][0]:,} fresh trials; the "
             f"kicker's exact best reply to the keeper concedes {low:.1f}%, the keeper's to "
             f"the kicker saves {up:.1f}% (each on as many fresh trials). The restricted "
             f"game's own value is {100 * game['restricted_value']:.1f}% after "
             f"{len(game['history'])} double-oracle iterations "
             f"({game['wall_seconds'] / 60:.0f} min).", "",
             *([f"The double oracle has **not converged**: NashConv's interval is above 1 "
                f"point, so the game's value is only bracketed, between {low:.1f}% (what the "
                f"keeper's mixture guarantees) and {up:.1f}% (what the kicker's concedes).", ""]
               if g["nash_conv"][1] > 0.01 else []),
             "- " + _gain_line("NashConv", g["nash_conv"]),
             "- " + _gain_line("the keeper's gain from deviating", g["keeper_gain"]),
             "- " + _gain_line("the kicker's gain from deviating", g["kicker_gain"]), ""]
    lines += ["The keeper's equilibrium strategy:", ""]
    lines += [f"- {line}" for line in keeper_summary(game)]
    for seq, w in sorted(zip(game["keepers"], game["x"], strict=True), key=lambda p: -p[1]):
        if w > 1e-3:
            lines.append(f"- {100 * w:.0f}%: {keeper_words(seq, game['keeper_actions'])} "
                         f"(`{''.join(map(str, seq))}`)")
    lines += ["", "The kicker's equilibrium strategy:", ""]
    reply = game.get("kicker_reply")
    if reply:
        tree, blind = reply["tree"], reply["blind"]
        lines += [f"- against the equilibrium keeper, the kicker that watches (the backward "
                  f"induction over the keeper's run-up) scores {_pct(tree)}; the best kicker "
                  f"that sees only its own observation, one shot at one cycle "
                  f"({_shot(game, blind['shot'])} at cycle {blind['cycle']}), {_pct(blind)} "
                  f"({tree['trials']:,} fresh trials each)"]
    for k, w in sorted(zip(game["kickers"], game["y"], strict=True), key=lambda p: -p[1]):
        if w > 1e-3:
            lines.append(f"- {100 * w:.0f}%: {kicker_words(k, game)}")
    return lines + [""]


def kicker_words(k: dict, game: dict) -> str:
    shot = re.fullmatch(r"shot ([-+0-9.]+) deg, power ([0-9.]+)", k["label"])
    if shot:
        angle, power = float(shot[1]), float(shot[2])
        return f"shoots {_where(angle)} at power {power:g}, after the run-up"
    timed = re.fullmatch(r"timed\[(\d+)@(\d+)\]", k["label"])
    if timed:
        return f"shoots {_shot(game, int(timed[1]))} at cycle {timed[2]}, whatever it sees"
    react = re.fullmatch(r"reactive\[(\d+)/(\d+),fallback (\d+)(,patient)?\]", k["label"])
    if react:
        return ("waits until the keeper moves off the centre, then shoots to the other side "
                f"({_shot(game, int(react[1]))} or {_shot(game, int(react[2]))}); a keeper "
                f"that stands gets {_shot(game, int(react[3]))} at the last cycle")
    if "against_support" not in k:
        return k["label"]
    moves = [f"against `{''.join(map(str, seq))}` it shoots at cycle {c} ({_shot(game, j)})"
             for seq, w, (c, j) in zip(game["keepers"], game["x"], k["against_support"],
                                       strict=True) if w > 1e-3]
    return f"{k['label']}: " + "; ".join(moves)


def _where(angle: float) -> str:
    if angle == 0:
        return "down the middle"
    return f"{abs(angle):.1f} deg to the keeper's {_side(angle)}"


def _shot(game: dict, j: int) -> str:
    power, angle = game["kicker_actions"][j]
    return f"{_where(angle)}, power {power:g}"


def render(data: dict) -> str:
    lines = ["# The games' exact values", "",
             "Each league scenario's value and both sides' equilibrium strategies from exact "
             "best responses: the double oracle (`penaltyzoo.league.equilibrium.exact_solution`) "
             "over the keeper's every blind run-up (7^6 sequences of its actions in the 6 "
             "cycles before the ball moves, then the oracle's reaction) and the kicker's exact "
             "reply (in `contested` its best shot; in `watching` the backward induction over "
             "what it has seen of the keeper's run-up, waiting or shooting at each cycle). The "
             "figures are measured on trials that did not choose the strategies. Generated by "
             "`python docs/make_exact_values.py`: do not edit by hand.", ""]
    for _, game in sorted(data.get("games", {}).items()):
        lines += [f"- command: `{game.get('command', data.get('command', ''))}`"]
    lines.append("")
    for name, game in sorted(data.get("games", {}).items()):
        lines += game_section(name, game)
    return "\n".join(lines)
