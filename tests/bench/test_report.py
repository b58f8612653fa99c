"""Statistics and aggregation of `oceanchat bench canyon`: Wilson intervals against published values and
exact binomial coverage, describe / mean CI against numpy and scipy, per-pipeline aggregation of
hand-made records, the JSON file and the Fig. 6 PNG."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import stats

from oceanchat.bench.report import (
    aggregate,
    aggregate_pipeline,
    describe,
    mean_ci95,
    plot_fig6,
    render_table,
    wilson_interval,
    write_json,
)
from oceanchat.core.errors import ConfigError, ParameterRangeError


@pytest.mark.parametrize(
    ("k", "n", "lo", "hi"),
    [
        # Textbook values of the 95 % Wilson score interval (z = 1.95996).
        (8, 10, 0.4902, 0.9433),
        (0, 10, 0.0, 0.2775),
        (10, 10, 0.7225, 1.0),
        (50, 100, 0.4038, 0.5962),
        (1, 20, 0.0089, 0.2361),
        (81, 263, 0.2553, 0.3662),  # Newcombe (1998), Stat. Med. 17:857, example (81/263)
    ],
)
def test_wilson_matches_known_values(k: int, n: int, lo: float, hi: float) -> None:
    a, b = wilson_interval(k, n)
    assert a == pytest.approx(lo, abs=6e-4)
    assert b == pytest.approx(hi, abs=6e-4)


def test_wilson_at_other_confidence_and_bad_input() -> None:
    # 99 % interval is wider than the 95 % one and contains it.
    a95, b95 = wilson_interval(7, 20)
    a99, b99 = wilson_interval(7, 20, 0.99)
    assert a99 < a95 < 0.35 < b95 < b99
    assert wilson_interval(0, 0) == (0.0, 1.0)
    with pytest.raises(ConfigError, match="successes"):
        wilson_interval(5, 3)
    with pytest.raises(ParameterRangeError, match="confidence"):
        wilson_interval(1, 3, 1.5)


@given(st.integers(1, 400), st.data())
def test_wilson_properties(n: int, data: st.DataObject) -> None:
    k = data.draw(st.integers(0, n))
    lo, hi = wilson_interval(k, n)
    assert 0.0 <= lo <= k / n <= hi <= 1.0
    # Symmetry: successes and failures swap the interval around 1/2.
    lo2, hi2 = wilson_interval(n - k, n)
    assert lo == pytest.approx(1.0 - hi2, abs=1e-12)
    assert hi == pytest.approx(1.0 - lo2, abs=1e-12)
    # More data at the same proportion gives a narrower interval.
    lo4, hi4 = wilson_interval(4 * k, 4 * n)
    assert hi4 - lo4 < hi - lo


@pytest.mark.parametrize(("p", "n"), [(0.3, 50), (0.8, 100), (0.5, 30)])
def test_wilson_exact_coverage_is_near_95_percent(p: float, n: int) -> None:
    """Exact coverage: the binomial probability of the k whose interval contains p."""
    cover = sum(
        stats.binom.pmf(k, n, p)
        for k in range(n + 1)
        if wilson_interval(k, n)[0] <= p <= wilson_interval(k, n)[1]
    )
    assert 0.92 < cover < 0.98


def test_describe_and_mean_ci_against_numpy_scipy() -> None:
    rng = np.random.default_rng(4)
    x = rng.gamma(2.0, 1.5, size=57)
    d = describe([*list(x), None, math.nan, "junk"])
    assert d["n"] == 57
    assert d["mean"] == pytest.approx(x.mean())
    assert d["median"] == pytest.approx(np.median(x))
    assert d["p95"] == pytest.approx(np.percentile(x, 95))
    lo, hi = mean_ci95(x)  # type: ignore[misc]
    ref = stats.t.interval(0.95, len(x) - 1, loc=x.mean(), scale=stats.sem(x))
    assert (lo, hi) == pytest.approx(ref)
    assert describe([]) == {"mean": None, "median": None, "p95": None, "min": None, "max": None, "n": 0}
    assert mean_ci95([]) is None
    assert mean_ci95([2.0]) == [2.0, 2.0]


def _rec(seed: int, pipeline: str, success: bool, **kw: object) -> dict[str, object]:
    r: dict[str, object] = {
        "scenario": "canyon-v0",
        "seed": seed,
        "pipeline": pipeline,
        "backend": "offline",
        "status": "done",
        "success": success,
        "outcome": "reached_exit" if success else "timeout",
        "planning_time_s": 1.0,
        "mission_time_s": 100.0,
        "sim_time_s": 100.0,
        "path_length_m": 110.0,
        "replans": 0,
        "collisions": 0,
    }
    r.update(kw)
    return r


def test_aggregate_pipeline_by_hand() -> None:
    recs = [
        _rec(0, "ltm", True, planning_time_s=1.0, mission_time_s=100.0, path_length_m=110.0, replans=2),
        _rec(1, "ltm", True, planning_time_s=3.0, mission_time_s=300.0, path_length_m=240.0, replans=0),
        _rec(2, "ltm", False, planning_time_s=5.0, mission_time_s=9999.0, path_length_m=50.0, collisions=3),
        _rec(3, "ltm", False, status="error", outcome="error", planning_time_s=None, mission_time_s=None),
    ]
    oracle = {("canyon-v0", 0): 100.0, ("canyon-v0", 1): 200.0, ("canyon-v0", 2): 100.0}
    e = aggregate_pipeline("ltm", recs, oracle)
    assert e["runs"] == 4 and e["successes"] == 2
    assert e["success_rate"] == 0.5
    assert e["success_ci95"] == pytest.approx(list(wilson_interval(2, 4)))
    assert e["planning_time_s"]["mean"] == pytest.approx(3.0)  # the error run has no time
    assert e["planning_time_s"]["median"] == pytest.approx(3.0)
    assert e["planning_time_s"]["n"] == 3
    # mission time and path ratio only over the successful runs
    assert e["mission_time_s"]["mean"] == pytest.approx(200.0)
    assert e["path_length_ratio"]["mean"] == pytest.approx((1.1 + 1.2) / 2)
    assert e["path_length_ratio"]["n"] == 2
    assert e["replans"]["total"] == 2.0 and e["replans"]["mean"] == pytest.approx(0.5)
    assert e["collisions"]["total"] == 3.0 and e["collisions"]["runs_with_collisions"] == 1
    assert e["outcomes"] == {"error": 1, "reached_exit": 2, "timeout": 1}
    assert e["errors"] == 1
    # a run without an oracle length has no ratio
    e2 = aggregate_pipeline("ltm", recs, {("canyon-v0", 0): 100.0})
    assert e2["path_length_ratio"]["n"] == 1


def test_aggregate_splits_by_pipeline_in_order_and_is_json() -> None:
    recs = [_rec(s, p, s % 2 == 0) for s in range(6) for p in ("llm", "ltm")]
    entries = aggregate(recs, ["ltm", "lm", "llm"])
    assert [e["pipeline"] for e in entries] == ["ltm", "lm", "llm"]
    assert [e["runs"] for e in entries] == [6, 0, 6]
    assert entries[1]["success_rate"] is None and entries[1]["planning_time_s"]["mean"] is None
    json.dumps(entries, allow_nan=False)  # strict JSON: no NaN anywhere


def test_planning_time_against_the_lm_baseline_by_hand() -> None:
    recs = [
        _rec(0, "lm", True, planning_time_s=10.0),
        _rec(1, "lm", True, planning_time_s=40.0),
        _rec(2, "lm", False, status="error", outcome="error", planning_time_s=None),
        _rec(0, "ltm", True, planning_time_s=1.0),  # 10 % of lm on seed 0
        _rec(1, "ltm", True, planning_time_s=2.0),  # 5 % on seed 1
        _rec(2, "ltm", True, planning_time_s=3.0),  # no lm time on seed 2: not paired
        _rec(0, "llm", True, planning_time_s=0.0),
    ]
    ltm, lm, llm = aggregate(recs, ["ltm", "lm", "llm"])
    vs = ltm["planning_time_vs_lm"]
    assert vs["ratio_of_means"] == pytest.approx(2.0 / 25.0)
    assert vs["paired_seeds"] == 2
    assert vs["paired_median"] == pytest.approx(0.075) and vs["paired_max"] == pytest.approx(0.1)
    assert llm["planning_time_vs_lm"]["ratio_of_means"] == 0.0
    assert "planning_time_vs_lm" not in lm
    # without lm in the sweep there is nothing to compare against
    assert "planning_time_vs_lm" not in aggregate(recs[3:], ["ltm", "llm"])[0]
    json.dumps([ltm, lm, llm], allow_nan=False)


def test_json_file_figure_and_table(tmp_path) -> None:  # type: ignore[no-untyped-def]
    recs = [
        _rec(s, p, (s + len(p)) % 3 != 0, planning_time_s=0.1 * (s + 1) * len(p))
        for s in range(9)
        for p in ("ltm", "lm", "llm")
    ]
    entries = aggregate(recs, ["ltm", "lm", "llm"])
    p = write_json(tmp_path / "r" / "report.json", {"pipelines": entries, "x": math.nan})
    back = json.loads(p.read_text())
    assert back["x"] is None and len(back["pipelines"]) == 3
    png = plot_fig6(entries, tmp_path / "fig6.png", title="t")
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    from rich.console import Console

    con = Console(record=True, width=200)
    con.print(render_table(entries, "t"))
    text = con.export_text()
    assert "LLM-task-motion" in text and "%" in text
    with pytest.raises(ConfigError):
        plot_fig6([], tmp_path / "empty.png")
