"""Statistics, aggregation, the terminal table, the JSON report and Fig. 6 of ``oceanchat bench canyon``.

Per pipeline (``ltm`` = LLM-task-motion, ``lm`` = LLM-motion, ``llm`` = LLM planning, the three methods
of the paper's Fig. 6) the report gives:

* ``success_rate`` with a 95 % Wilson score interval ``success_ci95`` (Wilson 1927, "Probable
  inference, the law of succession, and statistical inference", JASA 22:209; the interval
  recommended over the Wald one by Brown, Cai & DasGupta 2001, Statistical Science 16:101);
* ``planning_time_s``: computation time spent planning per run (s): mean, median, p95 and a 95 %
  Student-t interval of the mean (``mean_ci95``), over all runs;
* ``mission_time_s``: simulated time to finish (s), over the *successful* runs;
* ``path_length_m`` and ``path_length_ratio`` = flown path length / oracle path length (the shortest
  feasible path on the fully known map, see :mod:`oceanchat.bench.oracle`), over successful runs;
* ``replans`` and ``collisions``: mean, median, p95 and totals over all runs; ``outcomes``: counts.
* ``planning_time_vs_lm`` (when the sweep has ``lm`` and the pipeline is not ``lm``): this pipeline's
  planning time against the LLM-motion baseline's, the paper's comparison: ``ratio_of_means`` (mean
  over mean, all runs of each), and over the seeds both ran, ``paired_median`` / ``paired_p95`` /
  ``paired_max`` of the per-seed ratios and ``paired_seeds``.

Percentiles are numpy's default (linear interpolation). Undefined statistics (no runs to take them
over) are ``None`` in JSON.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.jsonsafe import json_safe

PIPELINE_LABELS = {"ltm": "LLM-task-motion", "lm": "LLM-motion", "llm": "LLM planning"}


def wilson_interval(successes: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval for a binomial proportion ``successes / n`` at ``confidence``.

    Returns (low, high) in [0, 1]; for ``n == 0`` the uninformative (0, 1).
    """
    from scipy.stats import norm

    check_range("confidence", confidence, 1e-9, 1.0 - 1e-12)
    if n < 0 or successes < 0 or successes > n:
        raise ConfigError("successes", f"need 0 <= successes <= n, got successes={successes}, n={n}")
    if n == 0:
        return (0.0, 1.0)
    z = float(norm.ppf(0.5 + 0.5 * confidence))
    p = successes / n
    z2n = z * z / n
    centre = (p + 0.5 * z2n) / (1.0 + z2n)
    half = z * math.sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / (1.0 + z2n)
    lo, hi = max(0.0, centre - half), min(1.0, centre + half)
    # Exact ends: with no successes (failures) the interval starts (ends) at 0 (1).
    if successes == 0:
        lo = 0.0
    if successes == n:
        hi = 1.0
    return (lo, hi)


def _finite(xs: Iterable[Any]) -> list[float]:
    out: list[float] = []
    for x in xs:
        if x is None or isinstance(x, bool):
            continue
        try:
            v = float(x)
        except (TypeError, ValueError):
            continue
        if math.isfinite(v):
            out.append(v)
    return out


def describe(xs: Iterable[Any]) -> dict[str, Any]:
    """mean, median, p95, min, max and n of the finite numbers in ``xs`` (None where there are none)."""
    v = _finite(xs)
    if not v:
        return {"mean": None, "median": None, "p95": None, "min": None, "max": None, "n": 0}
    a = np.asarray(v, dtype=float)
    return {
        "mean": float(a.mean()),
        "median": float(np.median(a)),
        "p95": float(np.percentile(a, 95)),
        "min": float(a.min()),
        "max": float(a.max()),
        "n": int(a.size),
    }


def mean_ci95(xs: Iterable[Any]) -> list[float] | None:
    """95 % Student-t confidence interval of the mean of the finite numbers in ``xs`` ([low, high]);
    None for fewer than one value, [x, x] for one value."""
    from scipy.stats import t as student_t

    v = _finite(xs)
    if not v:
        return None
    a = np.asarray(v, dtype=float)
    m = float(a.mean())
    if a.size < 2:
        return [m, m]
    half = float(student_t.ppf(0.975, a.size - 1)) * float(a.std(ddof=1)) / math.sqrt(a.size)
    return [m - half, m + half]


_clean = json_safe  # the report's JSON-safe copy (:func:`oceanchat.core.jsonsafe.json_safe`)


def aggregate_pipeline(
    pipeline: str,
    records: Sequence[Mapping[str, Any]],
    oracle_m: Mapping[tuple[str, int], float] | None = None,
) -> dict[str, Any]:
    """Statistics of one pipeline's run records (see the module docstring for the fields).

    ``records``: the run records of this pipeline (``results.jsonl`` lines: summary of
    ``run_mission`` plus scenario, seed, pipeline, backend, status). ``oracle_m``: oracle path length
    (m) per (scenario, seed); runs without a finite oracle length get no ratio.
    """
    oracle_m = oracle_m or {}
    n = len(records)
    succ = [r for r in records if r.get("success") is True]
    k = len(succ)
    ratios: list[float] = []
    for r in succ:
        ref = oracle_m.get((str(r.get("scenario")), int(r.get("seed", -1))))
        length = _finite([r.get("path_length_m")])
        if ref is not None and math.isfinite(ref) and ref > 0 and length:
            ratios.append(length[0] / ref)
    outcomes: dict[str, int] = {}
    for r in records:
        o = str(r.get("outcome"))
        outcomes[o] = outcomes.get(o, 0) + 1
    plan_t = [r.get("planning_time_s") for r in records]
    replans = _finite(r.get("replans") for r in records)
    coll = _finite(r.get("collisions") for r in records)
    lo, hi = wilson_interval(k, n)
    return _clean(
        {
            "pipeline": pipeline,
            "label": PIPELINE_LABELS.get(pipeline, pipeline),
            "runs": n,
            "successes": k,
            "success_rate": (k / n) if n else None,
            "success_ci95": [lo, hi],
            "planning_time_s": {**describe(plan_t), "mean_ci95": mean_ci95(plan_t)},
            "mission_time_s": describe(r.get("mission_time_s") for r in succ),
            "sim_time_s": describe(r.get("sim_time_s") for r in records),
            "wall_time_s": describe(r.get("wall_time_s") for r in records),
            "path_length_m": describe(r.get("path_length_m") for r in succ),
            "path_length_ratio": describe(ratios),
            "replans": {**describe(replans), "total": float(sum(replans))},
            "collisions": {
                **describe(coll),
                "total": float(sum(coll)),
                "runs_with_collisions": int(sum(1 for c in coll if c > 0)),
            },
            "outcomes": dict(sorted(outcomes.items())),
            "errors": sum(1 for r in records if r.get("status") == "error"),
            # the navigation error at the end, as a share of the distance flown (%), and the GPS fixes
            "navigation_error_pct": describe(r.get("navigation_error_pct") for r in records),
            "navigation_error_m": describe(r.get("navigation_error_m") for r in records),
            "navigation_fixes": describe(r.get("navigation_fixes") for r in records),
        }
    )


def aggregate(
    records: Iterable[Mapping[str, Any]],
    pipelines: Sequence[str],
    oracle_m: Mapping[tuple[str, int], float] | None = None,
) -> list[dict[str, Any]]:
    """One :func:`aggregate_pipeline` entry per pipeline, in the order of ``pipelines``."""
    by: dict[str, list[Mapping[str, Any]]] = {p: [] for p in pipelines}
    for r in records:
        p = str(r.get("pipeline"))
        if p in by:
            by[p].append(r)
    entries = [aggregate_pipeline(p, by[p], oracle_m) for p in pipelines]
    if by.get("lm"):
        for e in entries:
            if e["pipeline"] != "lm":
                e["planning_time_vs_lm"] = planning_time_vs(by[e["pipeline"]], by["lm"])
    return entries


def planning_time_vs(records: Sequence[Mapping[str, Any]], reference: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Planning time of ``records`` against ``reference`` (run records): the ratio of the means over all
    runs, and the per-seed ratios over the (scenario, seed) pairs both have (median, p95, max)."""
    mine = _finite(r.get("planning_time_s") for r in records)
    ref = _finite(r.get("planning_time_s") for r in reference)
    ref_by = {(r.get("scenario"), r.get("seed")): r.get("planning_time_s") for r in reference}
    paired: list[float] = []
    for r in records:
        a = _finite([r.get("planning_time_s")])
        b = _finite([ref_by.get((r.get("scenario"), r.get("seed")))])
        if a and b and b[0] > 0:
            paired.append(a[0] / b[0])
    mean_ref = float(np.mean(ref)) if ref else math.nan
    return _clean(
        {
            "ratio_of_means": float(np.mean(mine)) / mean_ref if mine and ref and mean_ref > 0 else None,
            "paired_seeds": len(paired),
            "paired_median": float(np.median(paired)) if paired else None,
            "paired_p95": float(np.percentile(paired, 95)) if paired else None,
            "paired_max": max(paired) if paired else None,
        }
    )


def write_json(path: str | Path, obj: Any) -> Path:
    """Write ``obj`` as strict, indented JSON (NaN -> null); returns the path."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(json.dumps(_clean(obj), indent=2, allow_nan=False) + "\n", encoding="utf-8")
    return p


def _fmt(x: Any, spec: str = ".2f") -> str:
    return "-" if x is None else format(float(x), spec)


def format_stats(stats: Mapping[str, Any], keys: Sequence[str] = ("mean", "median", "p95"), spec: str = ".2f") -> str:
    """A :func:`describe` dict's ``keys`` as table text, e.g. ``"0.30 / 0.28 / 0.46"`` (``-`` where None)."""
    return " / ".join(_fmt(stats.get(k), spec) for k in keys)


def format_success(entry: Mapping[str, Any]) -> str:
    """An entry's success rate and Wilson interval as table text, e.g. ``"97% [92, 99]"``."""
    lo, hi = entry["success_ci95"]
    rate = entry["success_rate"]
    return f"{_fmt(None if rate is None else 100 * rate, '.0f')}% [{100 * lo:.0f}, {100 * hi:.0f}]"


def format_collisions(entry: Mapping[str, Any]) -> str:
    """An entry's collision total and the number of runs with one, e.g. ``"3 (2)"``."""
    return f"{entry['collisions']['total']:.0f} ({entry['collisions']['runs_with_collisions']})"


def render_table(entries: Sequence[Mapping[str, Any]], title: str) -> Any:
    """A rich Table of the per-pipeline entries."""
    from rich.table import Table

    t = Table(title=title)
    cols = (
        "pipeline",
        "runs",
        "success (95% CI)",
        "planning s mean / median / p95",
        "mission s (success) mean / median",
        "path / oracle mean / p95",
        "replans mean",
        "collisions (runs)",
        "nav error % median / p95",
    )
    for c in cols:
        t.add_column(c, justify="left" if c == "pipeline" else "right")
    for e in entries:
        t.add_row(
            f"{e['pipeline']} ({e['label']})",
            str(e["runs"]),
            format_success(e),
            format_stats(e["planning_time_s"]),
            format_stats(e["mission_time_s"], ("mean", "median"), ".0f"),
            format_stats(e["path_length_ratio"], ("mean", "p95"), ".3f"),
            _fmt(e["replans"]["mean"], ".1f"),
            format_collisions(e),
            format_stats(e.get("navigation_error_pct") or {}, ("median", "p95"), ".2f"),
        )
    return t


def plot_fig6(entries: Sequence[Mapping[str, Any]], path: str | Path, title: str = "") -> Path:
    """The paper's Fig. 6 as a PNG: per pipeline, the success rate (Wilson 95 % interval as error bars)
    and the mean planning computation time per run (95 % t-interval of the mean as error bars)."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure

    if not entries:
        raise ConfigError("pipelines", "nothing to plot: no pipeline has runs")
    labels = [str(e["label"]) for e in entries]
    x = np.arange(len(entries))
    rate = np.array([e["success_rate"] if e["success_rate"] is not None else np.nan for e in entries])
    lo = np.array([e["success_ci95"][0] for e in entries])
    hi = np.array([e["success_ci95"][1] for e in entries])
    rate_err = np.vstack([np.nan_to_num(rate - lo), np.nan_to_num(hi - rate)])
    tm = np.array(
        [
            e["planning_time_s"]["mean"] if e["planning_time_s"]["mean"] is not None else np.nan
            for e in entries
        ]
    )
    ci = [e["planning_time_s"].get("mean_ci95") or [np.nan, np.nan] for e in entries]
    t_err = np.vstack(
        [np.nan_to_num(tm - np.array([c[0] for c in ci])), np.nan_to_num(np.array([c[1] for c in ci]) - tm)]
    )
    t_err = np.clip(t_err, 0.0, None)
    t_err[0] = np.minimum(t_err[0], np.nan_to_num(tm))  # a time is never negative: clip the bar at 0
    colors = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd"]
    fig = Figure(figsize=(9.0, 3.8), dpi=120)
    ax1, ax2 = fig.subplots(1, 2)
    ax1.bar(x, 100 * np.nan_to_num(rate), yerr=100 * rate_err, capsize=6, color=colors[: len(x)])
    ax1.set_xticks(x, labels)
    ax1.set_ylim(0, 108)
    ax1.set_ylabel("success rate (%)")
    ax1.set_title("success rate (95% Wilson CI)")
    for i, e in enumerate(entries):
        ax1.text(i, 101, f"n={e['runs']}", ha="center", va="bottom", fontsize=8)
    ax2.bar(x, np.nan_to_num(tm), yerr=t_err, capsize=6, color=colors[: len(x)])
    ax2.set_xticks(x, labels)
    ax2.set_ylabel("planning computation time per run (s)")
    ax2.set_title("computation time (mean, 95% CI)")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(p, format="png")
    return p
