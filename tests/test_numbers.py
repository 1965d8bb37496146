"""One way to write every number (penaltyzoo.analysis.numbers), and reports that keep to it: no
float with more than four decimals or in exponent notation, the answer in the first ten lines."""

from __future__ import annotations

import math
import re

import pytest

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.numbers import RETIRED_TERMS
from penaltyzoo.analysis.report import RunData, write_report
from penaltyzoo.league.reports.report import write_league_report
from tests.synthetic import make_records
from tests.test_league import run_league

# a number in a word of its own (not a commit hash or a name): too many decimals, or an exponent
LONG_DECIMALS = re.compile(r"(?<![\w.])\d+\.\d{5,}(?![\w.])")
EXPONENT = re.compile(r"(?<![\w.])\d+(?:\.\d+)?[eE][+-]?\d+(?![\w.])")


def raw_floats(text: str) -> list[str]:
    return LONG_DECIMALS.findall(text) + EXPONENT.findall(text)


def test_the_detector_finds_what_it_must():
    assert raw_floats("x 0.9666666666666667 y") == ["0.9666666666666667"]
    assert raw_floats("Elo 1.2e+03, p 3e-05") == ["1.2e+03", "3e-05"]
    assert not raw_floats("commit `8bcde1c5e3` 81.2% [77.0, 85.0] 0.1234 seed1e5")


@pytest.mark.parametrize("value, shown", [
    (numbers.rate(0.8123), "81.2%"), (numbers.points(0.012), "+1.2 pts"),
    (numbers.points(-0.012), "-1.2 pts"), (numbers.points(0.012, signed=False), "1.2 pts"),
    (numbers.rate_interval(0.81, 0.77, 0.85), "81.0% [77.0, 85.0]"),
    (numbers.points_interval(0.012, -0.005, 0.03), "+1.2 pts [-0.5, +3.0]"),
    (numbers.rating(1203.4), "1203"), (numbers.count(12000), "12,000"),
    (numbers.decimal(1234.5), "1,234"), (numbers.decimal(0.000123), "0.0001"),
    (numbers.decimal(2.7734), "2.77"), (numbers.p_value(3e-5), "<0.0001"),
    (numbers.p_value(0.00031), "0.0003"),
    (numbers.p_value(0.0123), "0.012"), (numbers.rate(math.nan), numbers.MISSING),
    (numbers.rate(None), numbers.MISSING)])
def test_each_kind_of_number_has_one_form(value, shown):
    assert value == shown


@pytest.mark.parametrize("x", [1e-9, 3.3e-5, 0.9666666666666667, 1.2e3, 123456.789, -0.5])
def test_no_formatter_writes_an_exponent_or_long_decimals(x):
    shown = [numbers.decimal(x), numbers.rate(x), numbers.points(x), numbers.rating(x)]
    for text in shown + ([numbers.p_value(abs(x))] if abs(x) <= 1 else []):
        assert not raw_floats(f" {text} "), text


def test_the_run_report_writes_no_raw_float_and_opens_with_its_answer(tmp_path):
    df = make_records(300, {"left": 0.6, "centre": 0.8, "right": 0.9}, seed=4)
    summary = {"status": "passed", "seed": 1, "accuracy": 0.9666666666666667,
               "evaluation": {"save_rate": 0.9666666666666667, "trials": 300,
                              "save_rate_ci95": [0.93, 0.981234567]},
               "elo": 1234.5678, "tiny": 3.3e-5, "wall_seconds": 12.3456789}
    paths = write_report([RunData("solo", df, summary)], tmp_path, "Solo")
    for key in ("markdown", "html"):
        text = paths[key].read_text(encoding="utf-8")
        assert not raw_floats(text), raw_floats(text)[:5]
    lines = paths["markdown"].read_text(encoding="utf-8").splitlines()
    answer = "\n".join(lines[:10])
    assert "save rate **" in answer and "weak side" in answer


def test_the_league_report_writes_no_raw_float_and_opens_with_its_answer(tmp_path):
    _, out = run_league(tmp_path, league={"probe_shots": True})
    md = write_league_report(out, tmp_path / "report").read_text(encoding="utf-8")
    assert not raw_floats(md), raw_floats(md)[:5]
    answer = "\n".join(md.splitlines()[:10])
    assert "League value" in answer and "exploitability" in answer
    assert "pts" in answer and " pp" not in md


# NashConv or an exploitability followed by a number in percent, within a few characters
IN_PERCENT = re.compile(r"(?i)(nashconv|exploitability)\W{0,4}[-+]?\d+(\.\d+)?%")


def check(text: str, answer: str | None = None) -> None:
    """No raw float, no retired term, no exploitability in %; ``answer`` in the first ten
    lines."""
    assert not raw_floats(text), raw_floats(text)[:5]
    for term in RETIRED_TERMS:
        assert term not in text, term
    assert not IN_PERCENT.search(text), IN_PERCENT.search(text).group(0)
    if answer is not None:
        assert answer in "\n".join(text.splitlines()[:10]), text[:800]
