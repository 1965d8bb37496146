"""The golden commands of ``tests/golden/record.py`` give today what they gave when recorded.

Recorded at c7fb15a, before the package moved into its layered folders (issue 10); each later
re-recording is a commit of its own that says what changed the numbers and why.
"""

from __future__ import annotations

import json
import math

import pandas as pd
import pytest

from tests.golden import record

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def outputs(tmp_path_factory: pytest.TempPathFactory) -> dict:
    return record.produce(tmp_path_factory.mktemp("golden"))


@pytest.fixture(scope="module")
def golden() -> dict:
    return record.load(record.DATA)


def _same(a, b) -> bool:
    """JSON values equal, NaN equal to NaN."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return a == b


def test_every_golden_output_is_recorded(outputs, golden):
    assert sorted(outputs) == sorted(golden)


@pytest.mark.parametrize("name", ["train-beyond-shaped", "train-thesis-sparse-curriculum",
                                  "eval", "league"])
def test_trial_records_are_bit_identical(outputs, golden, name, tmp_path):
    # through Parquet, as the golden copy went, so that both carry the same dtypes
    path = tmp_path / f"{name}.parquet"
    outputs[name].to_parquet(path, index=False)
    pd.testing.assert_frame_equal(pd.read_parquet(path), golden[name], check_exact=True)


@pytest.mark.parametrize("name", ["train-beyond-shaped-summary",
                                  "train-thesis-sparse-curriculum-summary", "league-summary"])
def test_summaries_are_identical(outputs, golden, name):
    new = json.loads(json.dumps(outputs[name]))
    differing = sorted(k for k in set(new) | set(golden[name])
                       if not _same(new.get(k), golden[name].get(k)))
    assert not differing, f"{name}: keys differ: {differing}"


@pytest.mark.parametrize("name", ["eval-stdout", "reproduce"])
def test_printed_tables_are_identical(outputs, golden, name):
    assert outputs[name] == golden[name]
