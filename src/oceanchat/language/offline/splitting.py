"""Splitting a command into ordered clauses: 'X and Y', 'X then Y', 'X, Y' keep their order, 'X after Y'
puts Y first; 'on the way home', asides, run-on orders without a comma and appositives.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import pairwise

from oceanchat.language import lexicon as lx
from oceanchat.language.offline.constraints import _ORBIT_WORDS, _depth_noun_clause
from oceanchat.language.offline.core import _LIMIT_FOLLOWERS, _LIMIT_OPENERS, _SEQ_WORDS, _UNIT_WORDS
from oceanchat.language.offline.quantities import _side
from oceanchat.language.offline.repetition import _gerund
from oceanchat.language.offline.verbs import _verb_class
from oceanchat.language.tokens import Tok

_WAY_OWNERS = frozenset({"the", "your", "our", "its", "her"})


def _on_the_way_home(toks: list[Tok]) -> list[Tok]:
    """'photograph the buoy on the way (back) home', 'on your way back, photograph the buoy': the order, then
    home (the phrase had been dropped with the object: a photo of nothing ahead and no way home)."""
    words = [t.text for t in toks]
    for i in range(len(words) - 2):
        if words[i] != "on" or words[i + 1] not in _WAY_OWNERS or words[i + 2] != "way":
            continue
        j = i + 3
        while j < len(words) and words[j] in {"back", "home", "to", "base"}:
            j += 1
        said = words[i + 3:j]
        if not ({"back", "home"} & set(said)) or said[-1:] == ["to"]:
            continue
        rest = toks[j:]
        if i == 0 and rest and rest[0].is_punct:
            order = rest[1:]
        elif i > 0 and (not rest or all(t.is_punct for t in rest)):
            order = toks[:i]
            while order and order[-1].is_punct:
                order = order[:-1]
        else:
            continue
        if order:
            return [*order, Tok("then"), Tok("go"), Tok("home")]
    return toks


_WAY_STOP = frozenset(lx.VERBS) | _SEQ_WORDS | {"before", "after", "once", "when"}


def _on_the_way_to(toks: list[Tok]) -> list[Tok]:
    """'go to the rock on the way to the buoy', 'on your way to the wreck, swing by the glider': the order, then
    the place on the way to which it is done (the order's place had been dropped for the journey's). The
    journey is not added when a later order names that place again ('..., then inspect the wreck')."""
    words = [t.text for t in toks]
    for i in range(len(words) - 3):
        if words[i] != "on" or words[i + 1] not in _WAY_OWNERS or words[i + 2] != "way" or words[i + 3] != "to":
            continue
        j = i + 4
        while j < len(toks) and not toks[j].is_punct and words[j] not in _WAY_STOP:
            j += 1
        place = toks[i + 4:j]
        names = {t.text for t in place if t.text not in {"the", "a", "an", "that", "this"}}
        if not names or names & {"home", "base", "start"}:
            continue
        if i == 0:
            k = j + 1 if j < len(toks) and toks[j].is_punct else j
            end = k
            while end < len(toks) and not toks[end].is_punct and words[end] not in _SEQ_WORDS:
                end += 1
            order, rest = toks[k:end], toks[end:]
        else:
            order, rest = toks[:i], toks[j:]
            while order and order[-1].is_punct:
                order = order[:-1]
        if not order or _verb_class([t.text for t in order]) in {None, "stay", "avoid"}:
            continue
        later = {t.text for t in rest}
        journey = [] if names <= later else [Tok("then"), Tok("go"), Tok("to"), *place]
        return [*order, *journey, *rest]
    return toks


def _split_sequence(toks: list[Tok], nouns: frozenset[str] = frozenset()) -> list[list[Tok]]:
    """Split on the connectives and order the clauses ('X after Y' -> Y, X; 'after X, Y' -> X, Y)."""
    toks = _on_the_way_to(_on_the_way_home(toks))
    # "before you come home, survey the wreck": the order after the comma comes first; "survey the wreck, but
    # before that circle the rock": the order after 'before that' comes before the one in front of it
    if toks and toks[0].text == "before":
        comma = next((i for i, t in enumerate(toks) if t.is_punct), 0)
        if comma > 1 and comma + 1 < len(toks):
            first = toks[1:comma]
            if first[0].text.endswith("ing"):
                first = [Tok(_gerund(first[0].text)), *first[1:]]
            toks = [*toks[comma + 1:], Tok("then"), *first]
    cut = next((i for i in range(1, len(toks) - 2) if toks[i].text == "before" and toks[i + 1].text in {
        "that", "this", "then"}), 0)
    # "survey the wreck, but first take a picture of the warship": 'but first' puts its order in front too
    cut = cut or next((i - 1 for i in range(2, len(toks) - 1) if toks[i].text == "first" and toks[i - 1].text == "but"
                       and not toks[i + 1].is_punct), 0)
    if cut:
        head = toks[:cut]
        while head and (head[-1].is_punct or head[-1].text in {"but", "and", "though"}):
            head = head[:-1]
        tail = toks[cut + 2:]
        while tail and tail[0].is_punct:
            tail = tail[1:]
        # only the order said after 'but first' goes in front: "go to the pinnacle but first dive to 30 m, take a
        # picture once there" photographs the pinnacle after the journey (the whole rest had gone in front)
        stop = next((k for k, t in enumerate(tail) if t.text in {",", ";", "."} and k + 1 < len(tail)
                     and tail[k + 1].text not in _SEQ_WORDS), len(tail))
        tail, after = tail[:stop], tail[stop + 1:]
        if head and tail:
            return [*_split_sequence(tail, nouns), *_split_sequence(head, nouns), *(
                _split_sequence(after, nouns) if after else [])]
    if toks and toks[0].text in {"after", "once", "when"}:
        toks = toks[1:]
        leading_after = True
    else:
        leading_after = False
    # 'after' with lowest precedence: A after B after C -> C, B, A
    parts: list[list[Tok]] = [[]]
    # "you go small reef, after big reef, after return", "first you dive 20 m, after you go to the wreck": a
    # learner's list, where each ', after' is 'then' (two of them, or one after an opening 'first')
    comma_afters = sum(1 for a, b in pairwise(toks) if a.text == "," and b.text == "after")
    learner_list = comma_afters >= 2 or (comma_afters == 1 and toks[:1] != [] and toks[0].text == "first")
    for i, t in enumerate(toks):
        nxt = toks[i + 1].text if i + 1 < len(toks) else ""
        if learner_list and t.text == "after" and i > 0 and toks[i - 1].text == "," and nxt not in {
                "that", "this", "which", "it"}:
            parts[-1].append(Tok("then"))
            continue
        if t.text == "after" and i > 0 and toks[i - 1].text == "and" and nxt not in {"that", "this", "which", "it"}:
            parts[-1].append(Tok("then"))  # "turn left and after go forward": 'and after' is 'and then'
        elif t.text == "after" and i > 0 and toks[i - 1].text == "," and nxt in lx.VERBS \
                and not nxt.endswith("ing") and lx.VERBS[nxt] not in {"filler", "do"}:
            parts[-1].append(Tok("then"))  # "..., after go home": a learner's 'afterwards', as 'and after'
        elif (t.text == "after" and not leading_after and nxt not in {"that", "this", "which", "it"}
                and parts[-1]):
            parts.append([])
        elif parts[-1] and parts[-1][-1].text in {"after", "before"} and t.text.endswith("ing"):
            parts[-1].append(Tok(_gerund(t.text)))  # "before coming home": the gerund the tokenizer kept
        elif not parts[-1] and t.text.endswith("ing") and (i == 0 or toks[i - 1].text == "after"):
            parts[-1].append(Tok(_gerund(t.text)))  # "... after going to the buoy"
        else:
            parts[-1].append(t)
    ordered = list(reversed(parts))
    out: list[list[Tok]] = []
    for part in ordered:
        out.extend(_split_connectives(part, nouns))
    return out


# the first words of a limit said before its task ("without going deeper than 40 m go to the wreck")
_LIMIT_FIRST = _LIMIT_OPENERS | {"without", "never", "no", "not"}


def _split_connectives(toks: list[Tok], nouns: frozenset[str] = frozenset()) -> list[list[Tok]]:
    """The clauses of ``toks``; ``nouns``: the scene's words for its things ('warship'), which end a noun phrase."""
    clauses: list[list[Tok]] = [[]]
    seps = [""]  # the connective (or punctuation) that opened each clause
    i = 0
    while i < len(toks):
        t = toks[i]
        w = t.text
        nxt = toks[i + 1].text if i + 1 < len(toks) else ""
        if w == "next" and nxt == "to":
            clauses[-1].append(t)  # "the reef next to the pipeline" is a place, not a sequence
            i += 1
            continue
        way = [x.text for x in toks[i:i + 4]]
        if clauses[-1] and (way[:3] in (["on", "the", "way"], ["on", "your", "way"], ["on", "its", "way"])
                            or way[:2] == ["en", "route"]) and _verb_class([x.text for x in clauses[-1]]) in {
                                "stay", None}:
            # "hold at least 15 m depth on the way to the wreck": the limit, then the journey it limits
            clauses.append([Tok("go")])
            seps.append("")
            i += 2 if w == "en" else 3
            continue
        if clauses[-1] and (w in _RUNON_VERBS or (w in _RUNON_PHOTO and nxt in {"", "of", "it", "there", ","}))\
                and i > 0 and _ends_a_clause(toks[i - 1]) \
                and not (w == "turn" and (toks[i - 1].text in lx.LEFT_WORDS | lx.RIGHT_WORDS)) \
                and (_verb_class([x.text for x in clauses[-1]]) is not None or (
                    clauses[-1][0].text in _SHORTHAND and any(x.is_num for x in clauses[-1]))):
            clauses.append([t])  # "go to the rock take a photo of it": a new order without a connective
            seps.append("")
            i += 1
            continue
        if clauses[-1] and w in _SHORTHAND and i > 0 and (toks[i - 1].is_num or toks[i - 1].text in _UNIT_WORDS) \
                and i + 1 < len(toks) and toks[i + 1].is_num:
            clauses.append([t])  # "fwd 15m rt 45 fwd 15m": a new quantity after a finished one
            seps.append("")
            i += 1
            continue
        if clauses[-1] and clauses[-1][0].text in _LIMIT_FIRST and w in lx.VERBS and w not in _LIMIT_OPENERS \
                and i >= 2 and toks[i - 1].text in _UNIT_WORDS and toks[i - 2].is_num \
                and _verb_class([w]) not in {None, "stay", "avoid", "depth"}:
            clauses.append([t])  # "without going deeper than 40 m go to the wreck": the limit, then its task
            seps.append("")
            i += 1
            continue
        if w == "and" and [x.text for x in clauses[-1]] in (["go"], ["come"]) and nxt in lx.VERBS:
            clauses[-1] = []  # "go and survey the wreck": one action
            i += 1
            continue
        limit_by_number = w in _LIMIT_OPENERS and i + 1 < len(toks) and toks[i + 1].is_num and any(
            x.text in _LIMIT_FOLLOWERS - {"at"} for x in toks[i + 2:i + 5])  # "keeping 3 m off the bottom"
        negated_limit = w in {"no", "not", "never"} and (nxt in _COMPARATIVES or _limit_noun_ahead(toks, i + 1))
        # "no faster than 1 m/s"; "(with) no descent beyond 35 m", "no dives below 30 m": a limit on the task
        if w == "with" and nxt in {"no", "never"} and _limit_noun_ahead(toks, i + 2) and clauses[-1] and _verb_class(
                [x.text for x in clauses[-1]]) not in {None, "depth"}:
            i += 1  # "transit the canyon with no descent beyond 35 m": 'with' only joins the limit to its task
            continue
        avoid_after_task = w == "avoid" and _verb_class([x.text for x in clauses[-1]]) not in {None, "avoid", "stay"}
        if clauses[-1] and (w == "without" or avoid_after_task or (w in _LIMIT_OPENERS and nxt in _LIMIT_FOLLOWERS)
                            or limit_by_number
                            or (negated_limit and _verb_class([x.text for x in clauses[-1]]) not in {None, "depth"})):
            clauses.append([t])
            seps.append("")
            i += 1
            continue
        if t.is_punct or w in _SEQ_WORDS or w == "before" or (w == "after" and nxt in {"that", "this", "which",
                                                                                        "it"}):
            if w == "after":
                i += 1  # skip 'that'
            if clauses[-1]:
                clauses.append([])
                seps.append(w)
            elif w in {"then", "next", "afterwards", "afterward"}:
                seps[-1] = "then"  # ", then ...": the stronger connective names the clause
            i += 1
            continue
        clauses[-1].append(t)
        i += 1
    out: list[list[Tok]] = []
    for c, sep in zip(clauses, seps, strict=True):
        if c and out and sep == "," and _is_aside(c):
            continue  # "survey reef 1 (it's the big brain coral one)": a remark about it, not an order
        if c and out and sep == "," and _is_box(c) and _verb_class([t.text for t in out[-1]]) == "survey" \
                and not any(t.text == "by" for t in out[-1]):
            # "survey reef 1, 80 by 40 metres": the size of that survey (not a second one), said before its place
            v = next((k + 1 for k, t in enumerate(out[-1]) if lx.VERBS.get(t.text) == "survey"), 1)
            out[-1] = [*out[-1][:v], *[t for t in c if not t.is_punct], Tok("around"), *out[-1][v:]]
            continue
        if c and out and sep in {",", "and", "with"} and _is_survey_size(c) \
                and _verb_class([t.text for t in out[-1]]) == "survey":
            # "survey the wreck, 40 m wide and 90 m long", "..., lanes 5 m apart": the size of that survey, said
            # after it (each part had been a clause of its own, not understood)
            out[-1] = [*out[-1], *[t for t in c if not t.is_punct]]
            continue
        if c and out and sep == "," and _bare_angle(c) and _side([t.text for t in out[-1]]) is not None \
                and not any(t.is_num for t in out[-1]):
            out[-1] = [*out[-1], *[t for t in c if not t.is_punct]]  # "hard starboard, ninety degrees": its angle
            continue
        if c and out and sep == "," and _bare_length(c) and _takes_a_depth_only(out[-1], nouns):
            # "circle the wreck three times, 30 m": after a task with a place and no length of its own, a bare
            # length is the depth to hold (it had been a 30 m survey of nothing)
            out.append([*[t for t in c if not t.is_punct and t.text not in _DOWN_WORDS], Tok("depth")])
        elif c and out and sep in {"then", "next", "afterwards", "afterward"} and _depth_noun_clause(c) is not None:
            # "go to the buoy, then depth 20 m": after 'then' a depth on its own is the next step (a change of
            # depth there), not the depth of the journey before it ("head to the buoy, depth 20 m")
            out.append([Tok("then"), *c])
        elif c and out and (_is_appositive(c) or _renames_last(out[-1], c, sep) or (sep in {",", "and"} and _continues_phrase(out[-1], c, nouns))):
            out[-1] = [*out[-1], *c]  # "go to the reef, the left one"; "thread the narrow, winding canyon"
        elif c:
            out.append(c)
    return out


_DOWN_WORDS = frozenset({"down", "deep", "below", "under"})
_ASIDE_OPENERS = (("it", "is"), ("that", "is"), ("which", "is"), ("this", "is"), ("it's",), ("that's",), ("thats",))
_ASIDE_STOP = lx.NEGATIONS | _UNIT_WORDS | {"off", "limits", "limit", "bounds", "out", "no", "go", "fragile",
                                            "dangerous", "unsafe"}


def _is_aside(clause: Sequence[Tok]) -> bool:
    """'it's the big brain coral one', 'that is the wooden one': a remark that describes, with no order in it."""
    words = [t.text for t in clause if not t.is_punct]
    n = next((len(p) for p in _ASIDE_OPENERS if tuple(words[:len(p)]) == p), 0)
    rest = words[n:]
    return bool(n and rest and rest[0] in {"the", "a", "an"}) and _verb_class(rest) is None \
        and not set(rest) & _ASIDE_STOP


def _is_box(clause: Sequence[Tok]) -> bool:
    """'80 by 40 metres', '80 m by 40 m': the two sides of an area, said on their own."""
    toks = [t for t in clause if not t.is_punct]
    k = 2 if len(toks) > 1 and toks[1].text in lx.LENGTH_UNITS else 1
    return len(toks) >= k + 3 and toks[0].is_num and toks[k].text == "by" and toks[k + 1].is_num \
        and toks[k + 2].text in lx.LENGTH_UNITS and len(toks) == k + 3
# the words of a survey's size said on its own ('40 m wide', 'a 100 m square', 'lanes 5 m apart', '5 m spacing')
_SIZE_WORDS = frozenset({"wide", "across", "broad", "long", "square", "by", "x", "apart", "spacing", "spaced",
                         "lanes", "lines", "tracks", "transects", "lane", "line", "track", "transect"})
_SIZE_PLACE_PREPS = frozenset({"around", "round", "over", "at", "near", "centred", "centered", "about"})
_SIZE_PADDING = frozenset({"a", "an", "with", "and", "of", "box", "area", "grid", "patch", "between", "the",
                           "every"})  # 'lanes every 5 m'



def _is_survey_size(clause: Sequence[Tok]) -> bool:
    """'40 m wide', 'and 90 m long', 'a 100 m square', 'lanes 5 m apart': a survey's size and nothing else, or
    then where it lies ('90 m long around the wreck')."""
    toks = [t for t in clause if not t.is_punct]
    cut = next((k for k, t in enumerate(toks) if t.text in _SIZE_PLACE_PREPS), len(toks))
    place = [t.text for t in toks[cut:]]
    if (any(t.is_num for t in toks[cut:]) and place[:1] != ["at"]) or (place and _verb_class(place) is not None):
        return False
    toks = toks[:cut]
    words = [t.text for t in toks]
    return _has_length(toks) and bool(set(words) & _SIZE_WORDS) and all(
        t.is_num or t.text in lx.LENGTH_UNITS or t.text in _SIZE_WORDS or t.text in _SIZE_PADDING for t in toks)


_VERTICAL_WORDS = _DOWN_WORDS | {"up", "deeper", "shallower", "higher", "lower"}


def _has_length(toks: Sequence[Tok]) -> bool:
    return any(t.is_num and k + 1 < len(toks) and toks[k + 1].text in lx.LENGTH_UNITS for k, t in enumerate(toks))


def _bare_angle(clause: Sequence[Tok]) -> bool:
    """'ninety degrees', '45 deg': an angle and nothing else."""
    ws = [t for t in clause if not t.is_punct]
    return len(ws) == 2 and ws[0].is_num and ws[1].text in lx.ANGLE_UNITS


def _bare_length(clause: Sequence[Tok]) -> bool:
    """'30 m', and '55 m down' / '30 m deep' (a depth said by its direction)."""
    toks = [t for t in clause if not t.is_punct]
    return (len(toks) == 2 or (len(toks) == 3 and toks[2].text in _DOWN_WORDS)) and toks[0].is_num \
        and toks[1].text in lx.LENGTH_UNITS


def _takes_a_depth_only(clause: Sequence[Tok], nouns: frozenset[str]) -> bool:
    """A clause going to, round or through a named place whose task takes no length (not a move, a survey)."""
    words = [t.text for t in clause]
    if any(t.is_num and k + 1 < len(clause) and words[k + 1] in _UNIT_WORDS for k, t in enumerate(clause)):
        return False
    orbit = bool(set(words) & (_ORBIT_WORDS | {"around"}))
    if _verb_class(words) not in {"go", "inspect", "look", "check", "return", "reach"} and not orbit:
        return False
    if set(words) & lx.FORWARD_WORDS or _side(words) is not None:
        return False
    return any(w in lx.OBJECT_NOUNS or w in nouns or w in lx.CANYON_NOUNS or w in lx.HOME_WORDS for w in words)


_COMPARATIVES = frozenset({"faster", "quicker", "slower", "deeper", "shallower", "more", "less", "higher", "lower",
                           "below", "above", "beyond", "over", "under", "further", "farther", "closer", "nearer"})
# nouns of going down, up or fast that a limit names ("no descent beyond 35 m", "no dives below 30 m")
_LIMIT_NOUNS = frozenset({"descent", "descents", "descend", "dive", "dives", "diving", "going", "dip", "dipping",
                          "sinking", "climb", "climbing", "ascent", "rising", "speed", "speeding", "depth", "depths"})


def _limit_noun_ahead(toks: Sequence[Tok], j: int) -> bool:
    """At ``j``, a noun of going down, up or fast, then a comparative and a number ('descent beyond 35 m',
    'dives below 30 m', 'going past 40 m')."""
    return j + 2 < len(toks) and toks[j].text in _LIMIT_NOUNS and toks[j + 1].text in _COMPARATIVES | {"past"} \
        and any(t.is_num for t in toks[j + 2:j + 4])


_SHORTHAND = lx.FORWARD_WORDS | lx.LEFT_WORDS | lx.RIGHT_WORDS
# verbs that open an order of their own when they follow a complete clause with no connective
_RUNON_VERBS = frozenset({"take", "photograph", "inspect", "survey", "circle", "orbit", "turn", "return", "surface",
                          "head", "go", "move", "proceed", "descend", "ascend", "dive", "come", "navigate", "transit",
                          "snap", "climb", "rise", "make", "grab", "get", "capture", "shoot"})
# a photo said by its noun alone, at the end of a run-on ("fwd 30m lft 45 fwd 30m pic")
_RUNON_PHOTO = frozenset({"picture", "pictures", "photo", "photos", "snapshot", "pic", "pics"})
_CLAUSE_END_WORDS = (frozenset(lx.OBJECT_NOUNS) | lx.CANYON_NOUNS | lx.HOME_WORDS | _UNIT_WORDS | lx.EXIT_WORDS
                     | lx.ENTRY_WORDS | lx.LEFT_WORDS | lx.RIGHT_WORDS | lx.SURFACE_NOUNS
                     | {"it", "there", "them", "here", "back", "forward", "ahead", "twice", "thrice", "once"}) - {
                         "far", "other", "start", "end", "top"}


def _ends_a_clause(t: Tok) -> bool:
    """A token an order can end on: a thing, a unit, a place, a side ('go to the rock', '10 m', 'left')."""
    return t.text in _CLAUSE_END_WORDS or (t.is_num and t.text not in {"1"})


_NOUN_WORDS = (frozenset(lx.OBJECT_NOUNS) | lx.CANYON_NOUNS | lx.HOME_WORDS | lx.CAMERA_NOUNS | lx.AREA_NOUNS
               | lx.SURFACE_NOUNS | lx.EXIT_WORDS | lx.ENTRY_WORDS | _UNIT_WORDS | lx.PRONOUNS)


def _continues_phrase(before: Sequence[Tok], after: Sequence[Tok], nouns: frozenset[str] = frozenset()) -> bool:
    """A comma between two adjectives of one noun phrase ('thread the narrow, winding canyon'): the clause
    before ends in a determiner and words that name nothing, and the part after has no verb and no number."""
    det = max((i for i, t in enumerate(before) if t.text in {"the", "a", "an", "that", "this"}), default=-1)
    tail = [t.text for t in before[det + 1:]]
    if det < 0 or not tail or any(not w.isalpha() or w in _NOUN_WORDS or w in nouns or w in lx.VERBS for w in tail):
        return False
    words = [t.text for t in after]
    return (not any(t.is_num or t.is_punct for t in after) and _verb_class(words) is None
            and words[0] not in _SEQ_WORDS and bool(set(words) & _NOUN_WORDS - lx.PRONOUNS))


def _renames_last(prev: Sequence[Tok], clause: Sequence[Tok], sep: str) -> bool:
    """'go to the reef -- the big one --' (the 'one' made 'reef'): a clause of a determiner, adjectives and the
    noun the clause before ends on, after a comma or dash, says which of them that was (it had been a second
    visit, and the first asked which reef)."""
    words = [t.text for t in clause if not t.is_punct]
    last = next((t.text for t in reversed(prev) if not t.is_punct), "")
    return sep not in {"then", "next", "afterwards", "afterward", "and"} and len(words) >= 3 and words[0] in {
        "the", "that", "this"} and words[-1] == last and last in lx.OBJECT_NOUNS and all(
        w.isalpha() and w not in lx.VERBS and w not in _SEQ_WORDS for w in words[1:-1])


def _is_appositive(clause: Sequence[Tok]) -> bool:
    """A clause that only picks among candidates: 'the left one', 'the one on the right', 'the first one'."""
    picks = lx.LEFT_WORDS | lx.RIGHT_WORDS | set(lx.ORDINALS) | set(lx.SPATIAL_ADJECTIVES) | set(
        lx.DISTANCE_ADJECTIVES)
    # the number words have made "one" a number by now: "the left one" is ['the', 'left', '1']
    words = ["one" if t.is_num and t.num == 1.0 and i > 0 and clause[i - 1].text in picks | {"the", "that"}
             else t.text for i, t in enumerate(clause)]
    if any(t.is_num and w != "one" for t, w in zip(clause, words, strict=True)) or _verb_class(words) is not None \
            or words[0] not in {"the", "on", "one"}:
        return False
    return ("one" in words and bool(set(words) & picks)) or (words[0] == "on" and bool(set(words) & picks))
