"""The ``penaltyzoo`` command line: a thin layer over the others."""

from penaltyzoo.cli.main import main

__all__ = ["main"]
