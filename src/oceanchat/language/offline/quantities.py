"""Quantities read from a clause: lengths and angles with their units, the side of a turn, compass headings
and courses ('onto 270', 'heading north'), and a survey's size, lane count and spacing.
"""

from __future__ import annotations

from collections.abc import Sequence

from oceanchat.language import lexicon as lx
from oceanchat.language.goal import SurveyArea
from oceanchat.language.offline.core import _UNIT_WORDS
from oceanchat.language.tokens import Tok


def _side(words: Sequence[str]) -> str | None:
    for w in words:
        if w in lx.LEFT_WORDS:
            return "left"
        if w in lx.RIGHT_WORDS:
            return "right"
    return None


def _length(toks: Sequence[Tok], used: set[int] | None = None) -> float | None:
    """First number followed by a length unit (or a bare number not followed by another unit), metres.
    ``used``: where to record the number token the value came from."""
    for i, t in enumerate(toks):
        if not t.is_num:
            continue
        nxt = toks[i + 1].text if i + 1 < len(toks) else ""
        if nxt in lx.LENGTH_UNITS:
            if used is not None:
                used.add(id(t))
            return round(float(t.num or 0.0) * lx.LENGTH_UNITS[nxt], 3)
    for i, t in enumerate(toks):
        if not t.is_num:
            continue
        nxt = toks[i + 1].text if i + 1 < len(toks) else ""
        prev = toks[i - 1].text if i > 0 else ""
        if nxt in lx.ANGLE_UNITS or nxt in lx.SPEED_UNITS or nxt in {"times", "x", "by", "photos", "pictures"} \
                or nxt in lx.CAMERA_NOUNS or prev in {"heading", "bearing", "course", "reef", "wreck", "rock"}:
            continue
        if nxt == "percent" or nxt in lx.TIME_UNITS:
            continue
        if used is not None:
            used.add(id(t))
        return round(float(t.num or 0.0), 3)
    return None


def _angle(toks: Sequence[Tok], used: set[int] | None = None) -> float | None:
    for i, t in enumerate(toks):
        if t.is_num:
            nxt = toks[i + 1].text if i + 1 < len(toks) else ""
            if nxt in lx.ANGLE_UNITS:
                if used is not None:
                    used.add(id(t))
                return float(t.num or 0.0) * lx.ANGLE_UNITS[nxt]
            if nxt in lx.LENGTH_UNITS or nxt in lx.SPEED_UNITS or nxt in lx.TIME_UNITS or nxt in {"times", "time", "x"}:
                continue
            if used is not None:
                used.add(id(t))
            return float(t.num or 0.0)
    return None


def _compass(toks: Sequence[Tok], words: Sequence[str], allow_letters: bool,
             used: set[int] | None = None) -> tuple[float, str] | None:
    """An absolute heading: 'north', 'NE', 'heading 045', 'bearing 270 degrees'."""
    for i, w in enumerate(words):
        if w in {"heading", "bearing", "course"} and i + 1 < len(toks) and toks[i + 1].is_num:
            if used is not None:
                used.add(id(toks[i + 1]))
            return float(toks[i + 1].num or 0.0) % 360.0, f"heading {toks[i + 1].text}"
    for i, w in enumerate(words):
        if w in lx.COMPASS and (w not in lx.AMBIGUOUS_COMPASS or allow_letters):
            nxt = words[i + 1] if i + 1 < len(words) else ""
            prev = words[i - 1] if i > 0 else ""
            if nxt in lx.OBJECT_NOUNS or nxt in lx.CANYON_NOUNS or nxt == "of" or (
                    prev == "the" and nxt not in {"", ",", ".", ";", "and", "then", "at", "for"}):
                continue  # 'the north reef', 'north of the wreck'
            return float(lx.COMPASS[w]), w
    return None


_REACH_ONLY = frozenset({"reach", "approach", "visit", "find", "locate", "join", "rendezvous", "meet"})
_COURSE_VERBS = frozenset({"steer", "head", "come", "helm"})


def _heading_onto(toks: Sequence[Tok]) -> int | None:
    """The index of a heading a turn goes onto: 'to heading 270', 'onto course 045', 'to 090' (three digits
    after 'to' / 'onto'); None for an amount of turn ('turn left 30 degrees', 'turn left to 30 degrees')."""
    words = [t.text for t in toks]
    for k, t in enumerate(toks):
        if not t.is_num or t.num is None or not 0.0 <= t.num < 360.0 or k == 0:
            continue
        prev = words[k - 1]
        if prev in {"heading", "course", "bearing"} and (k < 2 or words[k - 2] in {"to", "onto", "on", "for"}):
            return k
        if prev in {"to", "onto"} and len(t.text) == 3 and t.text.isdigit() and (
                k + 1 >= len(words) or words[k + 1] not in _UNIT_WORDS):
            return k
    return None


def _course_number(toks: Sequence[Tok]) -> tuple[int, float] | None:
    """A course given as a bare number: zero-padded ('steer 045', 'head 090'), or three digits right after a
    helm verb ('steer 270', 'come to 270', 'head 180'); never a number with a unit ('head 100 m')."""
    words = [t.text for t in toks]
    for k, t in enumerate(toks):
        if not t.is_num or t.num is None or not 0.0 <= t.num < 360.0:
            continue
        nxt = words[k + 1] if k + 1 < len(words) else ""
        if nxt in _UNIT_WORDS or nxt in {"times", "x", "by", "percent"} or nxt in lx.CAMERA_NOUNS:
            continue
        padded = len(t.text) == 3 and t.text.isdigit() and t.text[0] == "0"
        before = [w for w in words[max(0, k - 3):k] if w not in {"to", "onto", "round", "around", "a", "course",
                                                                  "due", "now"}]
        after_helm = bool(before) and before[-1] in _COURSE_VERBS and (len(t.text) == 3 or before[-1] == "steer")
        if padded or after_helm:
            return k, float(t.num)
    return None


def _survey_dims(toks: Sequence[Tok], used: set[int] | None = None) -> dict[str, float]:
    count = _lane_count(toks)
    dims = _survey_dims_values(toks, count)
    if used is not None:
        values = set(dims.values())
        used.update(id(toks[i]) for i, v in _survey_numbers(toks) if v in values or 2 * v in values)
        if count is not None and "track_spacing_m" in dims:
            used.add(id(toks[count[0]]))
    return dims


def _qualifier_after(words: Sequence[str], i: int) -> str:
    """The word after a number's unit ('20 m away' -> 'away'), or after a bare number."""
    j = i + 2 if i + 1 < len(words) and words[i + 1] in lx.LENGTH_UNITS else i + 1
    return words[j] if j < len(words) else ""


_LANE_WORDS = frozenset({"lanes", "lines", "tracks", "transects", "legs", "passes"})
#: ... of which these take a length as their spacing ('with 20 m lanes'; '20 m legs' says no spacing)
_SPACED_LANE_WORDS = _LANE_WORDS - {"legs", "passes"}


def _lane_count(toks: Sequence[Tok]) -> tuple[int, int] | None:
    """A count of lanes said as a bare number ('with 4 lanes'): (token index, count), or None."""
    for i, t in enumerate(toks[:-1]):
        if t.is_num and toks[i + 1].text in _LANE_WORDS and float(t.num or 0.0).is_integer():
            return i, int(t.num or 0)
    return None


def _survey_numbers(toks: Sequence[Tok]) -> list[tuple[int, float]]:
    """The numbers of a survey clause that can be sizes, in metres: (token index, value). A number takes its
    own length unit ('200 ft square' is 60.96 m), or the unit of the number after 'by' ('100 by 200 ft')."""
    words = [t.text for t in toks]
    other_units = frozenset(lx.ANGLE_UNITS) | frozenset(lx.SPEED_UNITS) | frozenset(lx.TIME_UNITS) | {
        "times", "x", "photos", "pictures", "percent"} | _LANE_WORDS
    out: list[tuple[int, float]] = []
    for i, t in enumerate(toks):
        if not t.is_num or (i + 1 < len(toks) and words[i + 1] in other_units):
            continue
        sized = i + 1 < len(words) and (words[i + 1] in lx.LENGTH_UNITS or words[i + 1] == "by")
        if i > 0 and ((words[i - 1] in lx.OBJECT_NOUNS and not sized)  # 'reef 2' names; 'wreck 80 m by' sizes
                      or words[i - 1] in {"heading", "bearing", "course", "from", "than", "at"}):
            continue
        if _qualifier_after(words, i) in {"away", "off", "standoff", "above", "below", "deep", "depth", "altitude",
                                          "high", "under", "beneath", "distance", "clear", "back", "from"}:
            continue
        unit = words[i + 1] if i + 1 < len(words) else ""
        if unit == "by" and i + 3 < len(words) and toks[i + 2].is_num and words[i + 3] in lx.LENGTH_UNITS:
            unit = words[i + 3]
        out.append((i, round(float(t.num or 0.0) * lx.LENGTH_UNITS.get(unit, 1.0), 3)))
    return out


_WIDE_WORDS = frozenset({"wide", "across", "broad"})


def _survey_dims_values(toks: Sequence[Tok], count: tuple[int, int] | None) -> dict[str, float]:
    """The survey's width, length and track spacing said in ``toks``; ``count``: its lanes said as a count
    (:func:`_lane_count`)."""
    words = [t.text for t in toks]
    nums = _survey_numbers(toks)
    dims: dict[str, float] = {}
    for k, (i, v) in enumerate(nums):
        nxt = words[i + 1] if i + 1 < len(words) else ""
        after = words[i + 2] if i + 2 < len(words) else ""
        if (nxt == "by" and k + 1 < len(nums)) or (nxt in lx.LENGTH_UNITS and after == "by" and k + 1 < len(nums)):
            dims["width_m"] = v
            dims["length_m"] = nums[k + 1][1]
            break
    if "width_m" not in dims:
        # 'survey the wreck, 40 m wide and 90 m long': each side named by its word (one alone is a square)
        sides = {side: v for i, v in nums for side, names in (("width_m", _WIDE_WORDS), ("length_m", {"long"}))
                 if _qualifier_after(words, i) in names}
        if len(sides) == 2:
            dims.update(sides)
    for i, w in enumerate(words):
        if w in {"spacing", "apart", "spaced"}:
            near = [v for j, v in nums if abs(j - i) <= 3]
            if near:
                dims["track_spacing_m"] = near[-1] if w != "spacing" else near[0]
        elif w == "every" and any(x in _SPACED_LANE_WORDS or x in {"lane", "line", "track", "transect"}
                                  for x in words[max(0, i - 3):i]):
            # 'with lanes every 5 m', 'a line every 8 m': the lanes' spacing (it had been the survey's size)
            near = [v for j, v in nums if j == i + 1]
            if near:
                dims["track_spacing_m"] = near[0]
        elif w in _SPACED_LANE_WORDS and i >= 2 and words[i - 1] in lx.LENGTH_UNITS:
            # 'with 20 m lanes': the lanes' spacing (a bare count, 'with 4 lanes', has no unit)
            near = [v for j, v in nums if j == i - 2]
            if near:
                dims["track_spacing_m"] = near[0]
        if w == "radius":
            near = [v for j, v in nums if abs(j - i) <= 4]
            if near:
                dims["width_m"] = dims["length_m"] = 2 * near[0]
    if "width_m" not in dims:
        sizes = [v for j, v in nums if "track_spacing_m" not in dims or v != dims["track_spacing_m"]]
        if sizes:
            dims["width_m"] = dims["length_m"] = sizes[0]
    if count is not None and count[1] >= 2 and "track_spacing_m" not in dims:
        # N lanes across the width, the first and the last on its edges (as the executive lays them out;
        # it flies more where the sensors' swath needs a narrower spacing)
        width = dims.get("width_m", float(SurveyArea.model_fields["width_m"].default))
        dims["track_spacing_m"] = round(width / (count[1] - 1), 3)
    return dims
