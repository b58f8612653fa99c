"""Repetition: 'twice', 'thrice', 'N times', a repeated block ('repeat 3 times'), laps of an object and
the depth a repeated block carries; a final order shouted again ('home, home, home') is said once.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from oceanchat.language import lexicon as lx
from oceanchat.language.goal import (
    ChangeDepth,
    Circle,
    GoToLandmark,
    InspectObject,
    MoveForward,
    ReturnHome,
    Surface,
    SurveyArea,
    TransitCanyon,
)
from oceanchat.language.offline.constraints import _LAP_NOUNS
from oceanchat.language.offline.core import MAX_TASKS, _Clarify, _Ctx, _Refuse
from oceanchat.language.tokens import Tok


def _repeat_count(t: Any) -> int:
    """The N of "N times": a whole number from 1 to MAX_TASKS, or a refusal that says why not."""
    n = float(t.num or 0.0)
    if not n.is_integer() or n < 1:
        raise _Refuse(f"cannot repeat an action {n:g} times; give a whole number of at least 1")
    if n > MAX_TASKS:
        raise _Refuse(f"repeating {n:g} times is more than the {MAX_TASKS} tasks one mission may hold")
    return int(n)


# the words of a repetition phrase besides its count ("do the following 2 times:", "repeat this sequence
# three times over:"); "following" may have been read as the verb "follow"
_REPEAT_PHRASE_WORDS = frozenset({"repeat", "do", "this", "that", "the", "following", "follow", "times", "x", "it",
                                  "sequence", "pattern", "steps", "over", "more", "in", "a", "row", "these", "next",
                                  "below", "actions", "moves", "manoeuvre", "manoeuvres", "maneuver", "maneuvers",
                                  "loop", "routine", "then", "please", "now", "run", "perform", "execute", "total",
                                  "move", "movements", "set", "block"})


def _repeat_blocks(toks: list[Tok]) -> list[tuple[int, list[Tok]]]:
    """'repeat three times: X, then Y' / 'do this twice: X and Y' -> the block after the colon, N times.
    Anything before the repetition phrase is an ordinary block of its own."""
    colons = [i for i, t in enumerate(toks) if t.text == ":"]
    comma_opened = False
    lead_n = _leading_count(toks)
    if lead_n is not None and not colons:
        # a count that opens the command with no colon or comma ("4 times fwd 25 m then turn right 90"): it
        # counts the whole sequence after it (it had counted only the first leg of the box)
        return [(lead_n[0], toks[lead_n[1]:])]
    if not colons:
        # a repetition phrase that opens the command before a comma ("three times over, take a pic then turn
        # right 120") opens the block like a colon
        comma = next((i for i, t in enumerate(toks) if t.text == ","), 0)
        if not comma or not any((t.num is None and t.text in lx.REPEAT_WORDS and lx.REPEAT_WORDS[t.text] > 1)
                                or (t.is_num and k + 1 < comma and toks[k + 1].text in {"times", "x"})
                                for k, t in enumerate(toks[:comma])):
            return [(1, toks)]
        colons, comma_opened = [comma], True
    # the first colon (or dash) that follows a repetition phrase opens the block ("go to the rock - then
    # repeat twice: X, Y")
    colon = next((i for i in colons if {"repeat", "times", "x", *lx.REPEAT_WORDS} & {
        t.text for t in toks[max(0, i - 4):i]}), colons[0])
    head, body = toks[:colon], toks[colon + 1:]
    # the repetition phrase is the last clause of the head
    cut = 0
    for i, t in enumerate(head):
        if t.is_punct or t.text in {"then", "and"}:
            cut = i + 1
    lead, phrase = head[:cut], head[cut:]
    words = [t.text for t in phrase]
    reps = 1
    for i, t in enumerate(phrase):
        if t.num is None and t.text in lx.REPEAT_WORDS:
            reps *= lx.REPEAT_WORDS[t.text]
        elif t.is_num and i + 1 < len(phrase) and phrase[i + 1].text in {"times", "x"}:
            reps *= _repeat_count(t)
    rest = [w for w in words if w not in _REPEAT_PHRASE_WORDS and w not in lx.REPEAT_WORDS
            and not any(t.is_num and t.text == w for t in phrase)]
    if (reps == 1 and ("repeat" not in words or comma_opened)) or rest or not body:
        return [(1, toks)]
    if reps == 1:
        raise _Clarify("How many times should the vehicle repeat '" + " ".join(t.text for t in body) + "'?")
    out: list[tuple[int, list[Tok]]] = [(1, lead)] if lead else []
    # the block ends at a full stop before a new order in sequence ("do this twice: X, Y. then come home": the
    # way home once, after the two rounds; it had been repeated with them)
    stop = next((i for i in range(len(body) - 1) if body[i].text in {".", ";"} and body[i + 1].text in _BLOCK_ENDERS), 0)
    if stop:
        return [*out, (reps, body[:stop]), (1, body[stop + 1:])]
    end = _mission_end(body)
    if end:
        # "repeat twice: forward 15 m then turn right, then surface": the order that ends the mission, after a
        # comma and 'then', closes the block of several steps; it is done once, after the rounds (it had been
        # repeated with them, surfacing mid-pattern)
        return [*out, (reps, body[:end]), (1, body[end:])]
    out.append((reps, body))
    return out


_END_ORDERS = frozenset({"surface", "home"})
_FILLER_AFTER_END = frozenset({"please", "now", "thanks", "again", "up", "the", "to", "back", "go", "come", "return",
                               "head", "and", "then", "finally", "straight", "at", "on", "it"})


def _mission_end(body: Sequence[Tok]) -> int:
    """Where the last order of a repeated block starts if it ends the mission (surface, go home), opened by a comma
    and 'then' (or 'finally', 'afterwards'), after a block of several steps of its own; 0 if not."""
    for i in range(len(body) - 2, 0, -1):
        opener = 2 if body[i + 1].text == "and" and i + 2 < len(body) and body[i + 2].text in _CLOSERS else 1
        if body[i].text == "," and body[i + opener].text in _CLOSERS:
            # (", and then surface": the same closing as ", then surface")
            tail = [t.text for t in body[i + opener + 1:] if not t.is_punct]
            head = [t.text for t in body[:i]]
            several = "then" in head or "and" in head or "," in head
            if several and tail and set(tail) & _END_ORDERS and all(
                    w in _END_ORDERS or w in _FILLER_AFTER_END or w in lx.HOME_WORDS for w in tail):
                return i + 1
            last = next((w for w in reversed(tail) if w not in _TRAILING_POLITE), "")
            if several and last in _ENDING_WORDS:
                # ", then go to the buoy and surface", ", and then head to the wreck and come home": orders that
                # end the mission, done once after the rounds (the surfacing had been repeated mid-pattern)
                return i + 1
            return 0
    return 0


_CLOSERS = frozenset({"then", "finally", "afterwards", "afterward", "lastly"})
_TRAILING_POLITE = frozenset({"please", "now", "thanks", "again", "straight", "away", "afterwards", "after"})
_ENDING_WORDS = frozenset({"surface", "home", "base", "dock", "mothership", "origin", "launch"})


def _leading_count(toks: list[Tok]) -> tuple[int, int] | None:
    """(count, words it takes) of 'twice' / 'N times' / 'N x' opening a sequence of several orders with no
    punctuation after it; None otherwise (a single order counts itself: "twice circle the rock")."""
    if not toks:
        return None
    if toks[0].num is None and lx.REPEAT_WORDS.get(toks[0].text, 1) > 1:
        n, k = lx.REPEAT_WORDS[toks[0].text], 1
    elif toks[0].is_num and len(toks) > 1 and toks[1].text in {"times", "x"}:
        n, k = _repeat_count(toks[0]), 2
    else:
        return None
    if k < len(toks) and toks[k].text == "over":
        k += 1
    rest = [t.text for t in toks[k:]]
    if not rest or toks[k].is_punct or not ({"then", ",", "and", ";"} & set(rest)):
        return None
    if any(w in lx.HOME_WORDS or w == "surface" for w in rest):
        return None  # "twice circle the rock and go home": an order that ends the mission is not repeated
    return n, k


_BLOCK_ENDERS = frozenset({"then", "finally", "afterwards", "afterward", "lastly", "after", "once", "when"})


_DEPTH_CAPABLE = (MoveForward, TransitCanyon, GoToLandmark, SurveyArea, InspectObject, Circle, ReturnHome)


def _attach_depth(steps: list[Any], depth_m: float, from_end: bool = False) -> list[Any]:
    """Give the clause's travelling tasks the depth to hold ('fly the canyon at 35 m'); with none,
    the depth becomes a change of depth before the clause's tasks (after them with ``from_end``)."""
    idx = [i for i, t in enumerate(steps) if isinstance(t, _DEPTH_CAPABLE)]
    if from_end and idx:
        # the last task, with the copies a count made of it ("circle the wreck three times, depth 30 m": all three)
        last = idx[-1]
        first = last
        while first > 0 and steps[first - 1] == steps[last]:
            first -= 1
        idx = list(range(first, last + 1))
    if not idx:
        change = Surface() if depth_m == 0.0 else ChangeDepth(depth_m=round(depth_m, 3))
        return [*steps, change] if from_end else [change, *steps]
    out = list(steps)
    for i in idx:
        out[i] = out[i].model_copy(update={"depth_m": round(depth_m, 3)})
    return out


_ROUND_SKIP = frozenset({"the", "a", "an", "that", "this", "our", "your"})
_ROUND_ONWARD = frozenset({"to", "towards", "toward", "into", "for", "onto"})


def _goes_round_object(words: Sequence[str], ctx: _Ctx) -> bool:
    """'go round the rock', 'swim around the wreck at 30 m': a travelling verb round a named object, with no
    place to go on to, is one orbit of it ('go round the rock to the reef' is a way to the reef)."""
    for k, w in enumerate(words):
        if w not in {"round", "around"}:
            continue
        rest = [x for x in words[k + 1:] if x not in _ROUND_SKIP]
        if not rest or set(words[k + 1:]) & _ROUND_ONWARD:
            return False
        head = rest[0]
        return head in lx.OBJECT_NOUNS or head in ctx.scene.ids() or head in ctx.scene_words or head in {"it", "them"}
    return False


def _extract_repetition(toks: list[Tok]) -> tuple[int, list[Tok]]:
    """Find 'twice' / 'thrice' / 'N times' / 'once' in a clause; return the count and the rest."""
    reps = 1
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        t = toks[i]
        if t.num is None and t.text in lx.REPEAT_WORDS:
            reps *= lx.REPEAT_WORDS[t.text]
            i += 1
            continue
        if t.num is None and len(t.text) > 1 and t.text[0] == "x" and t.text[1:].isdigit() and 1 < int(t.text[1:]) <= 1000:
            reps *= int(t.text[1:])  # "circle buoy x2": a count written as on a list (it had been dropped)
            i += 1
            continue
        if t.is_num and i + 1 < len(toks) and (toks[i + 1].text in {"times", "x"} or (
                toks[i + 1].text == "time" and (t.num or 0) >= 1 and (i == 0 or toks[i - 1].text not in {
                    "for", "at", "by", "in", "within"}))):
            # "two time" (a learner's singular) counts too; "for 2 time(s)" is a duration, left to be asked about
            reps *= _repeat_count(t)
            i += 2
            # "three times over", "twice more": words that only stress the count
            if i < len(toks) and toks[i].text in {"over", "more"}:
                i += 1
            elif [x.text for x in toks[i:i + 3]] == ["in", "a", "row"]:
                i += 3
            continue
        if t.is_num and i + 1 < len(toks) and (toks[i + 1].text in _LAP_NOUNS or (
                toks[i + 1].text in _LAP_SINGULARS and out and out[-1].text in _LIGHT_VERBS)):
            # "do 3 laps of the rock", "make 3 circle around it" (the singular after a light verb, as a learner
            # says it; the count had been dropped): the count; the noun stays (it names the orbit)
            reps *= _repeat_count(t)
            i += 1
            continue
        if t.text == "again":
            i += 1
            continue
        out.append(t)
        i += 1
    return reps, out


_LAP_SINGULARS = frozenset({"circle", "orbit", "loop", "lap", "circuit"})
_LIGHT_VERBS = frozenset({"make", "do", "perform", "complete", "fly", "swim", "run"})


def _gerund(word: str) -> str:
    """'going' -> 'go', 'coming' -> 'come' (the -ing forms the tokenizer keeps as ordinary words)."""
    stem = word[:-3]
    for cand in (stem, stem + "e", stem[:-1] if len(stem) > 2 and stem[-1] == stem[-2] else ""):
        if cand in lx.VERBS:
            return cand
    return word


# --- expansion: headings, relative depths, end state ----------------------------------------------


def _collapse_repeats(tasks: list[Any]) -> list[Any]:
    """'SURFACE SURFACE SURFACE!', 'home, home, home': a task that ends where it is once done (surface, return
    home) said again right after itself is said louder, not twice; other repeats ('circle it, circle it') stay."""
    out: list[Any] = []
    for t in tasks:
        if out and isinstance(t, (Surface, ReturnHome)) and t == out[-1]:
            continue
        out.append(t)
    return out
