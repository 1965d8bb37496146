"""The client tests train each library on penaltyzoo through its own documented entry point;
they need the ``clients`` extra (``pip install -e ".[clients]"``) and skip without it.

Every test here carries the ``clients`` marker, so that a run can leave out the slow trainings
alone: ``python -m pytest -m "not (slow and clients)"`` runs the fast client tests with the rest
of the suite, ``python -m pytest tests/clients -m slow`` the trainings."""

from __future__ import annotations

from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "clients: a test of an RL library on penaltyzoo "
                                       "(tests/clients/, the clients extra)")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        if HERE in Path(item.fspath).resolve().parents:
            item.add_marker(pytest.mark.clients)
