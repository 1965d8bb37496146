"""Progress bars of long loops (tqdm, imported only when a bar is shown)."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any


def progress_bar(enabled: bool, desc: str, total: int, initial: int = 0, unit: str = "trial"
                 ) -> Any:
    """A tqdm bar, or None when progress is off."""
    if not enabled:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=total, initial=initial, desc=desc, unit=unit, dynamic_ncols=True,
                leave=True)


def tick(bar: Any, recent: Sequence[bool], streak: int | None = None,
         stats: Callable[[], Mapping[str, Any]] | None = None) -> None:
    """One trial more on ``bar``: the save rate of the ``recent`` trials and, in training, the
    promotion ``streak`` and the exploration rate of the keeper's ``stats()`` if it has one."""
    if bar is None:
        return
    bar.update(1)
    if streak is None:
        bar.set_postfix(save100=f"{sum(recent) / len(recent):.2f}")
        return
    post = {"streak": streak, "save100": f"{sum(recent) / len(recent):.2f}"}
    eps = stats().get("epsilon") if callable(stats) else None
    if eps is not None:
        post["eps"] = f"{eps:.3f}"
    bar.set_postfix(post, refresh=False)
