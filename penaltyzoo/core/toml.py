"""TOML in and out, in one place: reading a file with errors that name it, and a small writer for
the resolved configs a run folder keeps.

Reading is the standard library's ``tomllib`` (the package requires Python 3.11, the only
version it is tested on).  The writer covers what configs hold: tables, arrays of tables,
arrays, strings, numbers and booleans.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

TOMLDecodeError = tomllib.TOMLDecodeError


def loads(text: str) -> dict[str, Any]:
    """A TOML document as a dict; :data:`TOMLDecodeError` if it is not valid TOML."""
    return tomllib.loads(text)


def read_toml(path: str | Path, what: str = "config") -> dict[str, Any]:
    """The TOML file ``path`` as a dict: ``FileNotFoundError`` if there is none, ``ValueError``
    naming the file if it is not valid TOML (``what`` says what the file should be)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{what} file {path} does not exist")
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as err:
        raise ValueError(f"{what} {path} is not valid TOML: {err}") from None


def dump_toml(data: Mapping[str, Any]) -> str:
    """A small TOML writer for resolved configs (tables, arrays, strings, numbers, booleans)."""
    out: list[str] = []
    _emit_table(out, [], dict(data))
    return "\n".join(out).strip() + "\n"


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v) if v == v else "nan"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{" + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + "}"
    if v is None:
        raise ValueError("TOML has no null: leave the key out instead")
    raise ValueError(f"cannot write {type(v).__name__} to TOML")


def _key(k: str) -> str:
    return k if k.replace("_", "").replace("-", "").isalnum() else _value(k)


def _is_table_array(v: Any) -> bool:
    return isinstance(v, (list, tuple)) and bool(v) and all(isinstance(x, Mapping) for x in v)


def _emit_table(out: list[str], path: list[str], table: dict[str, Any]) -> None:
    scalars = {k: v for k, v in table.items() if v is not None and not isinstance(v, Mapping)
               and not _is_table_array(v)}
    if path:
        out.append("")
        out.append(f"[{'.'.join(_key(p) for p in path)}]")
    for k, v in scalars.items():
        out.append(f"{_key(k)} = {_value(v)}")
    for k, v in table.items():
        if isinstance(v, Mapping):
            _emit_table(out, path + [k], {kk: vv for kk, vv in v.items() if vv is not None})
        elif _is_table_array(v):
            for item in v:
                out.append("")
                out.append(f"[[{'.'.join(_key(p) for p in path + [k])}]]")
                for kk, vv in item.items():
                    if vv is not None:
                        out.append(f"{_key(kk)} = {_value(vv)}")
