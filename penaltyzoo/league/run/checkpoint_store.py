"""A league's checkpoints on disk: the files in its folder's ``checkpoints/``, each checked
against the SHA-256 state.json records for it when read.

A checkpoint may need side files beside it (a DQN learner's replay segments,
:mod:`penaltyzoo.agents.dqn.replay_segments`): a learning task returns only the ones it wrote
(:mod:`penaltyzoo.league.workers.tasks`), the store writes them before the checkpoint that
names them, state.json records which side files each checkpoint needs (``checkpoint_files``)
and their SHA-256, and pruning keeps every side file a kept checkpoint needs.  So a learner's
folder grows by what it learned each generation, not by a copy of its whole replay.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from penaltyzoo.core.files import atomic_write_bytes, sha256_bytes
from penaltyzoo.train.run_folder import RunExists, RunFolder

RESUME = "the league cannot be resumed from it: choose another --out"


class CheckpointStore:
    """The league's checkpoints and their side files, as bytes, cached: a generation hands the
    same snapshot to many tasks."""

    def __init__(self, folder: RunFolder) -> None:
        self.folder = folder
        self._cache: dict[str, bytes] = {}
        self.sums: dict[str, str] = {}    # SHA-256 of each file, as state.json records them
        self.side: dict[str, list[str]] = {}    # checkpoint -> the side files it needs
        # learner checkpoints written in this generation -> their weights alone (a snapshot's)
        self._weights: dict[str, bytes] = {}

    def write(self, name: str, data: bytes, side: Mapping[str, str] | None = None,
              files: Mapping[str, bytes] | None = None) -> str:
        """Checkpoint ``name``, after the side ``files`` it brings (each checked against its
        SHA-256 in ``side``); ``side`` names every side file it needs, the ones written before
        (by an earlier checkpoint of the same learner) included."""
        side, files = dict(side or {}), dict(files or {})
        for file, content in files.items():
            if side.get(file) != sha256_bytes(content):
                raise ValueError(f"side file {file} of checkpoint {name} does not match the "
                                 "SHA-256 its task recorded for it (damaged in transit?)")
            self._put(file, content)
        for file, digest in side.items():
            if file not in files and self.sums.get(file) != digest:
                raise ValueError(f"checkpoint {name} needs side file {file}, which the league "
                                 "does not hold (or holds another version of)")
        self._put(name, data)
        self.side[name] = sorted(side)
        return name

    def _put(self, name: str, data: bytes) -> None:
        atomic_write_bytes(self.folder.checkpoint(name), data)
        self._cache[name] = data
        self.sums[name] = sha256_bytes(data)

    def note_weights(self, name: str, weights: bytes | None) -> None:
        """``weights``: learner checkpoint ``name``'s weights alone, for a snapshot of it."""
        if weights is not None:
            self._weights[name] = weights

    def snapshot(self, name: str, label: str) -> str:
        """The file a frozen snapshot ``label`` of learner checkpoint ``name`` plays from: its
        weights alone (``<label>-weights.ckpt``) where the learner gave them this generation,
        else the checkpoint itself."""
        weights = self._weights.get(name)
        return name if weights is None else self.write(f"{label}-weights.ckpt", weights)

    def end_generation(self) -> None:
        """Forget the weights noted: a snapshot is taken in the generation that made them (so
        a resumed league, which plays that generation again, takes the same ones)."""
        self._weights.clear()

    def read(self, name: str | None) -> bytes | None:
        """A checkpoint's bytes, checked against the SHA-256 the state recorded for it."""
        if name is None:
            return None
        if name not in self._cache:
            path = self.folder.checkpoint(name)
            want = self.sums.get(name)
            if want is None:
                raise RunExists(f"{self.folder.state_path} records no SHA-256 for checkpoint "
                                f"{path}, so it cannot be verified; {RESUME}")
            if not path.is_file():
                raise RunExists(f"{self.folder.state_path} names checkpoint file {path}, which "
                                f"does not exist; {RESUME}")
            data = path.read_bytes()
            if sha256_bytes(data) != want:
                raise RunExists(f"checkpoint {path} is damaged: its SHA-256 is not the one "
                                f"{self.folder.state_path.name} recorded when it was written; "
                                f"{RESUME}")
            self._cache[name] = data
        return self._cache[name]

    def read_files(self, name: str | None) -> dict[str, bytes]:
        """The side files checkpoint ``name`` needs, by name, each checked as :meth:`read`
        checks a checkpoint."""
        return {} if name is None else {f: self.read(f) for f in self.side.get(name, [])}

    def needed(self, names: Iterable[str | None]) -> set[str]:
        """The checkpoints ``names`` and every side file they need."""
        kept = {n for n in names if n}
        return kept | {f for n in kept for f in self.side.get(n, [])}

    def checksums(self, names: set[str | None]) -> dict[str, str]:
        """The SHA-256 of the checkpoints ``names`` and of their side files, for state.json."""
        return {n: self.sums[n] for n in sorted(self.needed(names)) if n in self.sums}

    def side_files(self, names: set[str | None]) -> dict[str, list[str]]:
        """state.json's ``checkpoint_files``: the side files of each of ``names`` that has
        any."""
        return {n: self.side[n] for n in sorted(n for n in names if n) if self.side.get(n)}

    def prune(self, keep: set[str | None]) -> None:
        """Delete the checkpoints and side files nothing refers to any more."""
        for name in self.folder.prune_checkpoints(self.needed(keep)):
            self._cache.pop(name, None)
            self.sums.pop(name, None)
            self.side.pop(name, None)

