"""docs/exact-values.md is what docs/make_exact_values.py renders from docs/exact-values.json
(no hand-written number), and the renderer says what a keeper's run-up does in words."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"


def _page_module():
    spec = importlib.util.spec_from_file_location("exact_values_page",
                                                  DOCS / "exact_values_page.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_page_is_rendered_from_the_measurement():
    data = json.loads((DOCS / "exact-values.json").read_text(encoding="utf-8"))
    page = (DOCS / "exact-values.md").read_text(encoding="utf-8")
    assert page == _page_module().render(data), \
        "docs/exact-values.md is stale: run python docs/make_exact_values.py --page-only"
    assert set(data["games"]) >= {"contested"}


def test_a_run_up_in_words():
    actions = [["dash", 100.0, 90.0], ["dash", 66.6, -90.0], ["dash", 0.0, 0.0]]
    words = _page_module().keeper_words([2, 2, 2, 1, 0, 2], actions)
    assert words == ("stands 3 cycles, then dashes at 66.6% power to its right for 1 cycle, "
                     "then dashes at 100% power to its left for 1 cycle, then stands 1 cycle, "
                     "then reacts to the ball (the oracle)")
