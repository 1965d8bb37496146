"""The page docs/exact-values.md from docs/exact-values.json (docs/make_exact_values.py)."""

from __future__ import annotations


def render(data: dict) -> str:
    return "# Exact values\n"
