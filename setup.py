"""The package list, which pyproject.toml's ``packages.find`` cannot express.

The repository keeps the built-in players and the configs in top-level folders (``agents/``,
``configs/``), but a wheel must not claim a generic top-level import name such as ``agents``
(the openai-agents SDK is imported by that name): they install under the package's namespace,
as ``penaltyzoo.agents`` and ``penaltyzoo.configs`` (TOML files only).  The scenarios' games
measured without learning (``penaltyzoo game-value``: ``V_grid``, which a league's report sets
its value beside) ship as data in ``penaltyzoo/data/game_values/``.  Everything else is in
pyproject.toml.
"""

from setuptools import find_packages, setup

# the repository's folder -> the package it installs as
RENAMED = {"penaltyzoo.agents": "agents", "penaltyzoo.configs": "configs"}

PLAYERS = ["penaltyzoo.agents", *(f"penaltyzoo.agents.{p}" for p in find_packages("agents"))]

setup(
    packages=[*find_packages(include=["penaltyzoo", "penaltyzoo.*"]), *PLAYERS,
              "penaltyzoo.configs"],
    package_dir=RENAMED,
    package_data={"penaltyzoo.configs": ["*.toml"], "penaltyzoo": ["data/game_values/*.json"]},
)
