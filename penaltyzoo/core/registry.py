"""The one registration pattern of every extension point: presets, observation encoders, action
sets, reward schemes, scenarios, keepers and kickers.

A :class:`Registry` maps short names to objects from three sources, looked up in this order:
names registered in this process (:meth:`Registry.register`), the built-in ones, and the
entry points of its group, so that an installed plug-in package adds an observation encoder or a
reward exactly as it adds a kicker::

    [project.entry-points."penaltyzoo.observations"]
    my-view = "my_package.views:MyView"

A registry may also accept ``module:attribute`` for objects not registered at all (the agent
registries do: ``my_kickers:OpenCorner``).  Every object is checked by the registry's
``check`` before it is returned, so a wrong plug-in fails with a message naming it, not later.

A registered factory that names a keyword in its ``spec_argument`` attribute also takes an
argument in the spec itself, after a colon: ``league:runs/league-small-seed0`` is the factory
registered as ``league`` with ``run_dir = "runs/league-small-seed0"``.  A spec splits there only
when the part before the colon is such a name, so ``module:attribute`` keeps its meaning for
every other module.

A module that moved keeps its old name for a while: ``renamed_modules`` maps an old module
prefix to its new one, and a ``module:attribute`` spec under the old prefix loads from the new
module with a ``DeprecationWarning`` (the agent registries map ``agents``, the built-in players'
top-level name before they were installed as ``penaltyzoo.agents``).
"""

from __future__ import annotations

import functools
import importlib
import importlib.util
import os
import sys
import warnings
from collections.abc import Callable, Iterator, Mapping
from importlib.metadata import EntryPoint, entry_points
from typing import Generic, TypeVar

T = TypeVar("T")

# ``entry_points()`` reads every installed distribution's metadata (tens of ms, each call):
# cached per group while sys.path and its folders are as they were (a ``pip install`` or a
# plug-in's dist-info written into a folder changes the folder's mtime)
_ENTRY_POINTS: dict[str, tuple[tuple[tuple[str, int], ...], dict[str, EntryPoint]]] = {}


def _path_key() -> tuple[tuple[str, int], ...]:
    key = []
    for p in sys.path:
        try:
            key.append((p, os.stat(p or ".").st_mtime_ns))
        except OSError:
            key.append((p, -1))
    return tuple(key)


def group_entry_points(group: str) -> dict[str, EntryPoint]:
    """The entry points of ``group`` by name, read again only when sys.path or one of its
    folders changed."""
    key = _path_key()
    cached = _ENTRY_POINTS.get(group)
    if cached is None or cached[0] != key:
        cached = (key, {ep.name: ep for ep in entry_points(group=group)})
        _ENTRY_POINTS[group] = cached
    return cached[1]


class Registry(Generic[T]):
    """Named objects of one kind (``kind`` is how errors call them, e.g. "keeper_observation")."""

    def __init__(self, kind: str, group: str, builtins: Mapping[str, T] | None = None,
                 check: Callable[[str, object], T] | None = None,
                 allow_module_path: bool = False, listing: str = "valid",
                 renamed_modules: Mapping[str, str] | None = None) -> None:
        self.kind = kind
        self.listing = listing          # how the error introduces the valid names
        self.group = group
        self._builtins: Mapping[str, T] = builtins if builtins is not None else {}
        self._registered: dict[str, T] = {}
        self._check = check
        self.allow_module_path = allow_module_path
        self.renamed_modules: Mapping[str, str] = dict(renamed_modules or {})

    # ------------------------------------------------------------------ adding
    def register(self, name: str, obj: T, *, replace: bool = False) -> T:
        """Make ``obj`` available as ``name`` in this process (for the rest of its life)."""
        if not isinstance(name, str) or not name or ":" in name:
            raise ValueError(f"a {self.kind} name must be a non-empty string without ':', "
                             f"got {name!r}")
        if not replace and name in self._registered:
            raise ValueError(f"{self.kind} {name!r} is already registered; pass replace=True")
        self._registered[name] = self._checked(name, obj)
        return obj

    def unregister(self, name: str) -> None:
        self._registered.pop(name, None)

    # ------------------------------------------------------------------ reading
    def _entry_points(self) -> dict[str, EntryPoint]:
        return group_entry_points(self.group)

    def names(self) -> list[str]:
        """Every name this registry answers to: the built-in ones in their order, then the
        registered and the plug-ins' names, sorted."""
        others = (set(self._registered) | set(self._entry_points())) - set(self._builtins)
        return [*self._builtins, *sorted(others)]

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and name in self.names()

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def get(self, name: str) -> T:
        """The object ``name`` names, or a ``ValueError`` that lists the valid names."""
        if not isinstance(name, str) or not name:
            raise ValueError(f"{self.kind} must be a non-empty string, got {name!r}")
        if name in self._registered:
            return self._registered[name]
        if name in self._builtins:
            return self._builtins[name]
        eps = self._entry_points()
        if name in eps:
            return self._checked(name, self._load_entry_point(name, eps[name]))
        with_argument = self._with_argument(name)
        if with_argument is not None:
            return with_argument
        if self.allow_module_path and ":" in name:
            return self._checked(name, self._load_module_path(name))
        hint = "; or give 'module:Class'" if self.allow_module_path else ""
        raise ValueError(f"unknown {self.kind} {name!r}; {self.listing}: "
                         f"{', '.join(self.names())}{hint}")

    def _with_argument(self, spec: str) -> T | None:
        """``name:argument`` where ``name`` is registered with a ``spec_argument``: the factory
        with that keyword bound to the argument (None for any other spec)."""
        name, colon, argument = spec.partition(":")
        if not colon or not name or name not in self.names():
            return None
        obj = self.get(name)
        keyword = getattr(obj, "spec_argument", None)
        if not isinstance(keyword, str):
            return None
        if not argument:
            raise ValueError(f"{self.kind} spec {spec!r}: {name!r} needs an argument after the "
                             f"colon ({keyword})")
        return functools.partial(obj, **{keyword: argument})  # type: ignore[return-value]

    def _load_entry_point(self, name: str, ep: EntryPoint) -> object:
        try:
            return ep.load()
        except Exception as err:   # a broken plug-in: say which one
            raise ValueError(f"{self.kind} {name!r}: its entry point {ep.value!r} (group "
                             f"{self.group}) cannot be loaded: {err}") from err

    def _current_module(self, spec: str, module_name: str) -> str:
        """``module_name``, or its new name (with a ``DeprecationWarning``) when it lies under a
        renamed prefix and the new module exists; a module of that old name that is no longer
        ours (another distribution's) keeps its name."""
        for old, new in self.renamed_modules.items():
            if module_name != old and not module_name.startswith(old + "."):
                continue
            current = new + module_name[len(old):]
            try:
                found = importlib.util.find_spec(current) is not None
            except ImportError:
                found = False
            if found:
                _, _, attr = spec.partition(":")
                warnings.warn(f"{self.kind} spec {spec!r}: module {old!r} is now {new!r}; write "
                              f"{current}:{attr} (the old name stops working in the next "
                              "release)", DeprecationWarning, stacklevel=2)
                return current
        return module_name

    def _load_module_path(self, spec: str) -> object:
        module_name, _, attr = spec.partition(":")
        module_name = self._current_module(spec, module_name)
        try:
            module = importlib.import_module(module_name)
        except ImportError as err:
            raise ValueError(f"{self.kind} {spec!r}: cannot import module {module_name!r} "
                             f"({err})") from err
        try:
            return getattr(module, attr)
        except AttributeError:
            raise ValueError(f"{self.kind} {spec!r}: module {module_name!r} has no attribute "
                             f"{attr!r}") from None

    def _checked(self, name: str, obj: object) -> T:
        return self._check(name, obj) if self._check is not None else obj  # type: ignore[return-value]
