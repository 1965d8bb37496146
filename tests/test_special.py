"""penaltyzoo.analysis.special gives scipy.stats's numbers bit for bit (so that importing it
instead of scipy.stats changes no result), and the statistics import no scipy.stats."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from scipy import stats

from penaltyzoo.analysis.special import fisher_two_sided, norm_ppf, norm_sf, t_ppf


def _tables():
    for n1 in range(0, 10):
        for n2 in range(0, 10):
            for s1 in range(n1 + 1):
                for s2 in range(n2 + 1):
                    yield (s1, n1 - s1), (s2, n2 - s2)
    rng = np.random.default_rng(0)
    for _ in range(400):                     # larger counts, lopsided and balanced
        n1, n2 = (int(v) for v in rng.integers(1, 600, 2))
        s1, s2 = int(rng.integers(0, n1 + 1)), int(rng.integers(0, n2 + 1))
        yield (s1, n1 - s1), (s2, n2 - s2)


def test_fisher_is_scipys_to_the_bit():
    mismatches = [(t, fisher_two_sided(t), stats.fisher_exact(t).pvalue) for t in _tables()
                  if fisher_two_sided(t) != min(1.0, stats.fisher_exact(t).pvalue)]
    assert not mismatches, mismatches[:5]


@pytest.mark.parametrize("q", [1e-9, 0.001, 0.025, 0.05, 0.5, 0.9, 0.95, 0.975, 0.995,
                               1 - 1e-9])
def test_quantiles_and_tails_are_scipys_to_the_bit(q):
    assert norm_ppf(q) == stats.norm.ppf(q)
    for df in (1, 2, 3, 9, 29, 1000):
        assert t_ppf(q, df) == stats.t.ppf(q, df)
    for x in (0.0, q, 1.0 + q, 3.7 * q, 8.5):
        assert norm_sf(x) == stats.norm.sf(x)


def test_the_statistics_and_tables_load_without_scipy_stats():
    code = ("import sys, penaltyzoo.analysis.tables, penaltyzoo.analysis.stats as s; "
            "s.two_sided_fisher(3, 10, 8, 10); s.wilson_interval(3, 10); s.mean_ci([1, 2, 4]); "
            "assert 'scipy.stats' not in sys.modules, 'scipy.stats was imported'")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)
