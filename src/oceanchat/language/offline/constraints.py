"""Depth phrases and constraints: a depth that goes into a clause's travelling task ('at 35 m'), a depth to
hold, limits ('without going deeper than 60 m', 'at two knots'), off-limits objects, and the check that
every number with a unit went into the goal.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from oceanchat.language import lexicon as lx
from oceanchat.language.goal import (
    ChangeDepth,
    Surface,
    TurnLeft,
    TurnRight,
)
from oceanchat.language.offline.core import (
    _DEPTH_NOT_AFTER,
    _HEDGES,
    _SEQ_WORDS,
    _UNIT_WORDS,
    _Clarify,
    _Ctx,
    _Refuse,
)
from oceanchat.language.offline.quantities import _side
from oceanchat.language.offline.references import _capabilities
from oceanchat.language.offline.verbs import _verb_class
from oceanchat.language.tokens import Tok

_VAGUE_AMOUNTS = frozenset({"bit", "little", "tad", "touch", "smidge", "slightly", "somewhat", "fraction"})
_HOLD_WORDS = frozenset({"hold", "maintain", "keep"})
# the words of a clause that only says how to go ("nice and slow", "slowly please", "take it easy")
_MANNER_WORDS = lx.SLOW_WORDS | frozenset({"nice", "and", "real", "very", "really", "nice'n", "n", "steady", "easy",
                                           "does", "it", "take", "go", "as", "possible", "please", "but", "yet",
                                           "so", "just", "keep", "quite", "super", "extra", "a", "bit", "little",
                                           "more", "the", "whole", "way", "all"})
# words that make a survey verb an orbit of its landmark ("circle the rock", "do a lap of the wreck")
_ORBIT_WORDS = frozenset({"circle", "orbit", "encircle", "round", "loop", "loops", "lap", "laps", "circuit",
                          "circuits", "orbits", "circles"})
# nouns an orbit is counted in: "do 3 laps of the rock" is three turns
_LAP_NOUNS = frozenset({"laps", "loops", "circuits", "orbits", "circles", "rounds"})
# what a survey may cover without a landmark: an area, or the pattern itself ("a lawnmower pattern")
_SURVEYABLE = lx.AREA_NOUNS | lx.CAMERA_NOUNS | lx.LOOK_NOUNS | frozenset({
    "pattern", "patterns", "lines", "tracks", "transects", "transect", "lanes", "whole", "entire", "local",
    "general", "survey", "surveys", "sweep", "scan", "mosaic", "map", "site", "spot", "place", "sea"})
_STANDOFF_WORDS = frozenset({"from", "away", "off", "clear", "distance", "standoff", "apart", "back", "radius", "range"})


def _depth_noun_clause(clause: Sequence[Tok]) -> tuple[int, float] | None:
    """A clause that is only a depth, with no verb ("depth 20 m", "at a depth of 20 m", "20 m depth"): the
    index of its number and the depth in metres, or None."""
    toks = [t for t in clause if not t.is_punct]
    words = [t.text for t in toks]
    j = 0
    while j < len(words) and words[j] in {"at", "a", "an", "in", "with"}:
        j += 1
    lead = j < len(words) and words[j] == "depth"
    if lead:
        j += 1
        if j < len(words) and words[j] in {"of", "at"}:
            j += 1
    if not (j + 1 < len(toks) and toks[j].is_num and words[j + 1] in lx.LENGTH_UNITS):
        return None
    tail = words[j + 2:]
    if not (lead and not tail) and tail not in (["depth"], ["deep"]):
        return None
    k = next(i for i, t in enumerate(clause) if t is toks[j])
    return k, float(toks[j].num or 0.0) * lx.LENGTH_UNITS[words[j + 1]]


def _hold_depth(clause: Sequence[Tok], ctx: _Ctx) -> float | None:
    """A clause that only holds a depth ("maintaining 20 m", "stay at a depth of 15 m", or after a task
    "..., depth 20 m"): the depth, or None."""
    words = [t.text for t in clause]
    noun = _depth_noun_clause(clause)
    if noun is not None:
        value = _checked_depth(round(noun[1], 3), ctx.scene.envelope.depth_rating_m)
        ctx.used.add(id(clause[noun[0]]))
        return value
    if not words or words[0] not in _HOLD_WORDS | {"stay", "remain"}:
        return None
    j = 1
    while j < len(words) and words[j] in {"at", "a", "an", "depth", "of", "constant", "steady", "to"}:
        j += 1
    if not (j + 1 < len(clause) and clause[j].is_num and words[j + 1] in lx.LENGTH_UNITS):
        return None
    if any(w not in {"depth", "deep", "throughout", ".", ",", "the", "whole", "way"} for w in words[j + 2:]):
        return None
    value = _checked_depth(round(float(clause[j].num or 0.0) * lx.LENGTH_UNITS[words[j + 1]], 3),
                           ctx.scene.envelope.depth_rating_m)
    ctx.used.add(id(clause[j]))
    return value


def _extract_depth_phrase(toks: list[Tok], ctx: _Ctx) -> tuple[float | None, list[Tok]]:
    """Take 'at 35 m', 'at 12 m depth', 'at a depth of 25 m', 'at depth 20 m' out of a clause (and 'at a
    maximum depth of 50 m' into the depth limit). Depth verbs ('dive to', 'stay at') keep their phrase."""
    words = [t.text for t in toks]
    if _verb_class(words) in {"dive", "rise", "depth", "stay", "surface"} or (words and words[0] in {
            "keep", "hold", "maintain", "remain", "stay"}):
        return None, toks
    rating = ctx.scene.envelope.depth_rating_m
    for i, w in enumerate(words):
        start = i + 1
        if w in _HOLD_WORDS and i > 0 and i + 2 < len(toks) and (
                toks[i + 1].is_num or words[i + 1] in {"at", "to"}) and _verb_class(words[:i]) is not None:
            # "holding 30 m", "maintaining at 20 m", "keeping to 25 m depth" after a travelling verb: the depth
            # to hold while doing it
            w, start = "at", i + (2 if words[i + 1] in {"at", "to"} else 1)
        if w not in {"at", "from", "with", "in"}:
            continue
        j = start
        if j < len(words) and words[j] in {"a", "an"}:
            j += 1
        hedged = j < len(words) and words[j] in _HEDGES and j + 1 < len(toks) and toks[j + 1].is_num
        if hedged:
            j += 1  # "at about 45 metres", "at roughly 30 m": the depth, said loosely
            start = j
        limit = j < len(words) and words[j] in {"maximum", "max", "most"}
        floor = j < len(words) and words[j] in {"minimum", "min", "least"}
        if limit or floor:
            j += 1
        has_depth_word = j < len(words) and words[j] == "depth"
        if has_depth_word:
            j += 1
            if j < len(words) and words[j] == "of":
                j += 1
        if not (j + 1 < len(toks) and toks[j].is_num and words[j + 1] in lx.LENGTH_UNITS):
            continue
        if j != start and not has_depth_word:
            continue  # "at a 30 m standoff"
        after = words[j + 2] if j + 2 < len(words) else ""
        trailing = after in {"depth", "deep"} or (w == "from" and after in {"down", "below", "under"})
        if not has_depth_word and not trailing and after in _DEPTH_NOT_AFTER:
            continue
        # "have a look at the rock from 30 m", "photograph the wreck from 20 metres down": after a place, the
        # depth to look from (a standoff is said with its word: "from 12 m away", "30 m off")
        from_place = w == "from" and (after in {"", ",", "."} or after in _SEQ_WORDS) and any(
            x in lx.OBJECT_NOUNS or x in lx.CANYON_NOUNS or x in ctx.scene_words for x in words[:i])
        if w != "at" and not (has_depth_word or trailing or from_place):
            continue  # "from 5 m away", "with a 15 m radius": not a depth ("from a depth of 30 m" is)
        value = round(float(toks[j].num or 0.0) * lx.LENGTH_UNITS[words[j + 1]], 3)
        if value < 0.0:
            raise _Refuse(f"a depth of {value:g} m is above the surface; depths are in [0, {rating:g}] m")
        ctx.used.add(id(toks[j]))
        end = j + 2 + (1 if trailing else 0)
        rest = toks[:i] + toks[end:]
        if limit:
            ctx.constraints["max_depth_m"] = min(value, rating)
            return None, rest
        if floor:
            if value > rating:
                raise _Refuse(f"staying below {value:g} m is outside the depth rating of {rating:g} m")
            ctx.constraints["min_depth_m"] = value
            return None, rest
        return _checked_depth(value, rating), rest
    n = len(toks)
    if n >= 4 and toks[n - 3].is_num and words[n - 2] in lx.LENGTH_UNITS and words[n - 1] == "deep" \
            and _verb_class(words[:n - 3]) is not None and any(
                w in lx.CANYON_NOUNS or w in lx.OBJECT_NOUNS or w in ctx.scene_words for w in words[:n - 3]):
        # "run the strait 50 m deep": after a task with a place, the depth to hold during it
        value = _checked_depth(round(float(toks[n - 3].num or 0.0) * lx.LENGTH_UNITS[words[n - 2]], 3), rating)
        ctx.used.add(id(toks[n - 3]))
        return value, toks[:n - 3]
    return None, toks


# units whose amount must be said (not single letters or words that are also ordinary words)
_AMOUNT_UNITS = frozenset(u for u in (*lx.LENGTH_UNITS, *lx.SPEED_UNITS, *lx.ANGLE_UNITS) if len(u) >= 3) - {"rad"}


def _check_all_used(toks: Sequence[Tok], ctx: _Ctx) -> None:
    """The invariant: every number with a unit went into the goal; otherwise ask about that part. A unit
    with no number before it ("a few metres", "some knots") is asked about too: its amount was not said."""
    words = [t.text for t in toks]
    for i, w in enumerate(words):
        if w in _AMOUNT_UNITS and not any(t.is_num for t in toks[max(0, i - 3):i]):
            part = " ".join(words[max(0, i - 3):i + 1])
            raise _Clarify(f"How many {w}? I did not understand the amount in '{part}'. " + _capabilities())
    for i, t in enumerate(toks):
        if not t.is_num or i + 1 >= len(toks) or words[i + 1] not in _UNIT_WORDS or id(t) in ctx.used:
            continue
        lo = i
        while lo > 0 and i - lo < 3 and not toks[lo - 1].is_punct and words[lo - 1] not in _SEQ_WORDS:
            lo -= 1
        hi = i + 2
        while hi < len(toks) and hi - i < 4 and not toks[hi].is_punct and words[hi] not in _SEQ_WORDS:
            hi += 1
        part = " ".join(words[lo:hi])
        what = "a duration" if words[i + 1] in lx.TIME_UNITS else f"'{t.text} {words[i + 1]}'"
        raise _Clarify(f"I did not understand the part '{part}': no task uses {what} ({t.text} {words[i + 1]}) "
                       "that way. Say it differently, or leave it out. " + _capabilities())


def _check_foreign_units(toks: Sequence[Tok]) -> None:
    """A number said with a unit of a quantity no task takes ('at 4 bar', 'with 2 litres', 'at 300 rpm', '20
    degrees celsius') is asked about, naming that part: it had been dropped, or its number read as metres ('dive
    to 3 bar': 3 m)."""
    words = [t.text for t in toks]
    for i, t in enumerate(toks):
        if not t.is_num:
            continue
        k = i + 2 if i + 2 < len(words) and words[i + 1] in lx.ANGLE_UNITS else i + 1  # "20 degrees celsius"
        if k >= len(words) or words[k] not in lx.FOREIGN_UNITS:
            continue
        part, said = _number_part(toks, i, k)
        raise _Clarify(f"I did not understand the part '{part}': no task uses '{said}' ({lx.FOREIGN_UNITS[words[k]]}). "
                       "Say it differently, or leave it out. " + _capabilities())


def _number_part(toks: Sequence[Tok], i: int, k: int) -> tuple[str, str]:
    """The part of the command to name when the number at ``i`` with its unit word at ``k`` is asked about: up to
    three words before it within its clause, and the number with its unit alone."""
    words = [t.text for t in toks]
    lo = i
    while lo > 0 and i - lo < 3 and not toks[lo - 1].is_punct and words[lo - 1] not in _SEQ_WORDS:
        lo -= 1
    return " ".join(words[lo:k + 1]), " ".join(words[i:k + 1])


_LENGTH_OF = frozenset({"length", "lengths"})


def _check_unknown_units(toks: Sequence[Tok], ctx: _Ctx) -> None:
    """A number said with a word the interpreter does not know ('20 cubits', 'to 10 leagues', 'at 20 zorks'),
    or measured in lengths of something ('3 boat lengths'), is asked about, naming that part: the word had been
    dropped, and the number read as metres ('dive to 10 leagues': 10 m) or lost."""
    words = [t.text for t in toks]
    for i, t in enumerate(toks):
        if not t.is_num or i + 1 >= len(toks):
            continue
        w = words[i + 1]
        k = i + 1
        if not (len(w) >= 3 and w.isalpha() and w not in ctx.keep and w not in ctx.scene_words and w not in _UNIT_WORDS):
            k = next((j for j in range(i + 1, min(i + 4, len(words))) if words[j] in _LENGTH_OF), 0)
            if not k or any(toks[m].is_punct or toks[m].is_num or words[m] in _UNIT_WORDS for m in range(i + 1, k)):
                continue
        part, said = _number_part(toks, i, k)
        raise _Clarify(f"I did not understand the part '{part}': what unit is '{said}'? Say it in metres, feet, "
                       "yards or nautical miles (knots for a speed). " + _capabilities())


# --- helpers ---------------------------------------------------------------------------------------


def _checked_depth(d: float, rating_m: float) -> float:
    if d > rating_m:
        raise _Refuse(f"a depth of {d:g} m is beyond the vehicle's depth rating of {rating_m:g} m")
    return round(d, 3)


def _depth_task(d: float, rating_m: float) -> Any:
    if d < 0.0:
        raise _Refuse(f"a depth of {d:g} m is above the surface; depths are in [0, {rating_m:g}] m")
    return Surface() if d == 0.0 else ChangeDepth(depth_m=_checked_depth(d, rating_m))


def _modified(base: list[Any], words: Sequence[str]) -> list[Any]:
    """Apply the SCAN-like direction modifiers: X left / X opposite left / X around left."""
    side = _side(words)
    if side is None:
        return base
    turn: Any = TurnLeft() if side == "left" else TurnRight()
    if "opposite" in words:
        return [turn, turn, *base]
    if "around" in words:
        return [turn, *base] * 4
    return [turn, *base]


def _has_home(words: Sequence[str]) -> bool:
    return any(w in lx.HOME_WORDS for w in words) or "started" in words


_OFF_LIMITS_TAILS = (("off", "limits"), ("off", "limit"), ("out", "of", "bounds"), ("out", "of", "limits"), ("no", "go"),
                     ("a", "no", "go"), ("a", "no", "go", "zone"), ("a", "no", "go", "area"), ("no", "go", "zone"),
                     ("no", "go", "area"), ("forbidden",), ("prohibited",), ("not", "allowed"), ("out",))
_COPULAS = frozenset({"is", "are", "be", "stays", "remains"})


def _off_limits(words: Sequence[str]) -> int | None:
    """'the warship is off limits', 'reef-east is a no-go zone', 'the pipeline's out of bounds': the index
    where the predicate begins (the object named before it is to be avoided), or None."""
    core = list(words)
    while core and core[-1] in {",", ".", "!", ";", "too", "also", "though"}:
        core.pop()
    for tail in _OFF_LIMITS_TAILS:
        n = len(tail)
        if len(core) > n and tuple(core[-n:]) == tail:
            k = len(core) - n
            if core[k - 1] in _COPULAS:
                k -= 1
            elif tail == ("out",):
                return None  # "... out" alone only after a copula ("the wreck is out")
            if k > 0 and _verb_class(core[:k]) is None:
                return k
    return None


_SPEED_PAD = frozenset({"speed", "at", "of", "a", "an", "max", "maximum", "top", "with", "about", "around", "roughly",
                        "approximately", "constant", "steady", "cruise", "cruising", "make", "do", "keep", "hold"})


def _only_a_speed(toks: Sequence[Tok]) -> bool:
    """The clause says a speed and nothing else ('1.5 kn', 'speed 1 m/s', 'at about 2 knots')."""
    nums = [i for i, t in enumerate(toks) if t.is_num]
    if not nums or not all(i + 1 < len(toks) and toks[i + 1].text in lx.SPEED_UNITS for i in nums):
        return False
    units = {i + 1 for i in nums}
    return all(t.is_punct or k in units or k in nums or t.text in _SPEED_PAD or t.text in lx.SLOW_WORDS
               for k, t in enumerate(toks))
