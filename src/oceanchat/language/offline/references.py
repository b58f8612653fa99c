"""References to objects and places: resolving a noun phrase against the scene (ids, kinds, descriptions,
ordinals, 'the reef nearest the wreck', 'the rock north of the glider', pronouns), places far outside
the operating area, unknown objects, and the scene's own words and descriptions of its objects.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from functools import lru_cache

import numpy as np

from oceanchat.language import lexicon as lx
from oceanchat.language.offline.core import (
    _PREPS_TO,
    _SEQ_WORDS,
    _TRAVERSE,
    _UNIT_WORDS,
    _Clarify,
    _Ctx,
    _Refuse,
    _Target,
)
from oceanchat.language.offline.quantities import _side
from oceanchat.language.offline.verbs import _verb_class
from oceanchat.language.scene import Landmark, SceneSummary
from oceanchat.language.tokens import Tok


def _scene_words(scene: SceneSummary) -> frozenset[str]:
    """The scene's own words (ids, kinds, descriptions), built once per distinct scene content."""
    return _scene_words_of(tuple((lm.id, lm.kind, lm.description) for lm in scene.landmarks)
                           + tuple((r.id, r.kind, " ".join(r.names)) for r in scene.regions))


@lru_cache(maxsize=256)
def _scene_words_of(items: tuple[tuple[str, str, str], ...]) -> frozenset[str]:
    words: set[str] = set()
    for ident, kind, description in items:
        words.add(ident.lower())
        words.update(_words_of(ident) | _words_of(kind) | _words_of(description))
    return frozenset(w for w in words if len(w) > 2)


def _scene_nouns(scene: SceneSummary) -> frozenset[str]:
    """The words that name the scene's things: the landmarks' ids and kinds ('warship', 'glider', 'reef'),
    not their descriptions' adjectives."""
    return frozenset(w for lm in scene.landmarks for w in _landmark_words(lm) if len(w) > 2)


_WORD_RE = re.compile(r"[a-z]+")


@lru_cache(maxsize=256)
def _region_name_words(names: tuple[str, ...]) -> frozenset[str]:
    """The words of a region's names that name it ('laccadive plateau' -> laccadive, plateau; not 'of', 'de')."""
    return frozenset(w for n in names for w in _words_of(n) if len(w) > 2 and w not in lx.COMMON_WORDS)


@lru_cache(maxsize=4096)
def _words_of(text: str) -> frozenset[str]:
    return frozenset(_WORD_RE.findall(text.lower()))


def _canon(word: str) -> str:
    return lx.OBJECT_NOUNS.get(word, word)


def _landmark_words(lm: Landmark) -> frozenset[str]:
    return _id_kind_words(lm.id, lm.kind)


@lru_cache(maxsize=1024)
def _id_kind_words(ident: str, kind: str) -> frozenset[str]:
    ws = _words_of(ident) | _words_of(kind)
    return ws | {_canon(w) for w in ws}


def _named_ahead(ctx: _Ctx) -> Landmark | None:
    """The one landmark the next clause names outright, for a 'there' / 'it' said before it ('go there and
    photograph the wreck'); None when it names none, or several, or only by a pronoun."""
    nxt = [Tok(w, float(w)) if _is_number_text(w) else Tok(w) for w in ctx.next_words]
    if not nxt or {t.text for t in nxt} & lx.PRONOUNS:
        return None
    saved = ctx.last_landmark
    try:
        target = _resolve_target(nxt, ctx, required=False)
    except (_Clarify, _Refuse):
        return None
    finally:
        ctx.last_landmark = saved
    return target.landmark if target.kind == "landmark" else None


def _is_number_text(w: str) -> bool:
    try:
        float(w)
    except ValueError:
        return False
    return True


_BARE_ENTRY = frozenset({"entry", "entrance", "mouth", "inlet"})


def _resolve_target(toks: Sequence[Tok], ctx: _Ctx, required: bool, avoiding: bool = False) -> _Target:
    """Find what a clause refers to, against the scene. A far-off place by name is refused for range (unless
    it is only to be avoided); a thing the scene does not have is asked about, by name."""
    scene = ctx.scene
    words = [t.text for t in toks]
    wset = set(words)
    far = None if avoiding else _far_place(words, ctx)
    if far is not None:
        env = scene.envelope
        raise _Refuse(f"{far} is far outside the vehicle's operating area, beyond its range of about "
                      f"{env.max_range_m / 1000:.0f} km ({env.endurance_h:g} h at {env.cruise_speed_m_s:g} m/s); it "
                      f"can reach only the places of this scene: {_object_list(scene)}")
    for w in words:
        if w in lx.DEEP_PLACES:
            return _Target("deep", word=w if w != "challenger" else "challenger deep", depth_m=lx.DEEP_PLACES[w])
    for i, w in enumerate(words):
        if i and toks[i - 1].is_num and w in lx.FOREIGN_UNITS:
            continue  # "at 4 atmospheres": a pressure (asked about), not a journey into the air
        if w in lx.IMPOSSIBLE_PLACES and not (w == "land" and "on" not in wset and "to" not in wset):
            return _Target("impossible", word=w)
    other = _other_target(toks, ctx)
    if other is not None:
        return _Target("landmark", landmark=other)
    related = _relation_target(toks, ctx)
    if related is not None:
        return _Target("landmark", landmark=related)
    # explicit ids
    for lm in scene.landmarks:
        if lm.id.lower() in wset:
            return _Target("landmark", landmark=lm)
    for r in scene.regions:
        if r.id.lower() in wset and r.kind == "canyon":
            return _Target("canyon", region=r, part=_canyon_part(words))
    bare_exit = "exit" in wset or ("far" in wset and wset & {"side", "end"}) or (
        "other" in wset and wset & {"side", "end"})
    if not wset & lx.CANYON_NOUNS and bare_exit and len(scene.canyons()) == 1:
        # "head to the exit", "get to the far side": the scene's one canyon
        return _Target("canyon", region=scene.canyons()[0], part="exit")
    if not wset & lx.CANYON_NOUNS and wset & _BARE_ENTRY and len(scene.canyons()) == 1 and not bare_exit:
        # "come back to the entrance", "return to the entry": the scene's one canyon's entry (it had been a bare
        # step forward, or the start, which is the entry only when the vehicle starts there)
        return _Target("canyon", region=scene.canyons()[0], part="entry")
    by_name = [c for c in scene.canyons() if _region_name_words(c.names) & wset]
    if by_name:
        # "cross the plateau", "transit the Strait of Juan de Fuca": the region by a name the scene gives it
        return _Target("canyon", region=by_name[0], part=_canyon_part(words))
    if wset & lx.CANYON_NOUNS:
        canyons = scene.canyons()
        if not canyons:
            raise _Clarify("There is no canyon in the scene summary. Known places: " + _object_list(scene))
        if len(canyons) > 1:
            picked = [c for c in canyons if _words_of(c.id) & wset]
            if len(picked) != 1:
                raise _Clarify("Which canyon: " + ", ".join(c.id for c in canyons) + "?")
            canyons = tuple(picked)
        return _Target("canyon", region=canyons[0], part=_canyon_part(words))
    described = _description_match(words, scene)
    if described is not None:
        return _Target("landmark", landmark=described)
    if wset & {"home", "base", "origin", "launch", "dock", "mothership", "departure"} or (
            wset & {"start", "beginning", "started", "deployment", "initial"} and not wset & lx.CANYON_NOUNS):
        return _Target("home")
    if "surface" in wset:
        return _Target("surface")
    # object nouns (and the scene's own words) -> candidates
    heads = [w for w in words if w in lx.OBJECT_NOUNS]
    scene_nouns = [w for w in words if w not in lx.COMMON_WORDS and w not in lx.VERBS and w not in lx.COMPASS
                   and w not in lx.SPATIAL_ADJECTIVES and w not in lx.DISTANCE_ADJECTIVES
                   and (any(w in _landmark_words(lm) for lm in scene.landmarks)
                        or (w not in _NOT_NAMING and any(w in _words_of(lm.description) for lm in scene.landmarks)))]
    if not heads and not scene_nouns and wset & _VESSEL_WORDS and _verb_class(words) in _OBJECT_ACTIONS \
            and not wset & _RETURN_WORDS:
        # "photograph the boat", "inspect the boat": with a verb that acts on an object, the vessel is the scene's
        # one landmark described as one (the fishing boat wreck), not the support ship the vehicle returns to
        vessels = [lm for lm in scene.landmarks if wset & _VESSEL_WORDS & (_words_of(lm.description) | _landmark_words(lm))
                   or any(v in lm.kind for v in wset & _VESSEL_WORDS)]  # 'ship': a shipwreck
        if len(vessels) == 1:
            return _Target("landmark", landmark=vessels[0])
    if heads or scene_nouns:
        specific = [h for h in heads if _canon(h) != "*"]  # "the wreck site": the wreck, not any site
        head = _canon(specific[-1]) if specific else _canon(heads[-1]) if heads else scene_nouns[-1]
        if head == "*":
            cands = list(scene.landmarks)
        else:
            cands = [lm for lm in scene.landmarks if head in _landmark_words(lm)
                     or head in _words_of(lm.description)]
        if not cands:
            noun = heads[-1] if heads else head
            raise _Clarify(f"There is no {noun} in the scene summary. Known objects: {_object_list(scene)}. "
                           "Which one do you mean?")
        lm = _disambiguate(cands, toks, ctx)
        return _Target("landmark", landmark=lm)
    if wset & lx.AREA_NOUNS and not _area_on_pronoun(words):
        return _Target("area")
    if wset & lx.PRONOUNS and (wset & _PREPS_TO or _area_on_pronoun(words) or words[0] in {"inspect", "photograph", "examine", "survey"}
                               or required or {"at", "of"} & wset):
        if ctx.last_landmark is not None:
            lm2 = scene.landmark(ctx.last_landmark)
            if lm2 is not None:
                return _Target("landmark", landmark=lm2)
        ahead = _named_ahead(ctx)
        if ahead is not None and wset & {"there", "it"}:
            # "go over there and take a picture of the rock": the place the next order names
            return _Target("landmark", landmark=ahead)
        raise _Clarify("Where do you mean by '" + next(w for w in words if w in lx.PRONOUNS) + "'? Known objects: "
                       + _object_list(scene))
    # (a feature to fly through or across is asked about by the travelling verb, naming the scene's route)
    unknown = None if avoiding or wset & _TRAVERSE else _unknown_object(words, ctx)
    if unknown is not None:
        raise _Clarify(f"I do not know {_article(unknown)} '{unknown}' in this scene. Known objects: {_object_list(scene)}. "
                       "Which one do you mean?")
    if required:
        named = _named_object(words)
        if named is not None:
            raise _Clarify(f"There is no {named} in this scene. Known objects: {_object_list(scene)}. "
                           "Which one do you mean?")
        raise _Clarify("Which object do you mean? Known objects: " + _object_list(scene))
    return _Target("none")


# what centres an area on a place: "a 100 m square around it", "a box centred on it", "the area over it"
_AREA_CENTRES = frozenset({"around", "round", "about", "on", "over", "surrounding", "encompassing", "covering",
                           "including", "above", "of"})


def _area_on_pronoun(words: Sequence[str]) -> bool:
    """'survey a 100 m square around it', 'a box centred on it': the area is centred on the place the pronoun
    stands for (it had been an area centred on the vehicle's start, the place dropped)."""
    return any(w in _AREA_CENTRES and words[k + 1] in {"it", "that", "this"}
               for k, w in enumerate(words[:-1]))


_VESSEL_WORDS = frozenset({"boat", "vessel", "ship"})
_OBJECT_ACTIONS = frozenset({"photo", "inspect", "survey", "look"})
_RETURN_WORDS = frozenset({"back", "return", "home", "recover", "recovery", "aboard", "onto", "land"})


_QUANTIFIERS = frozenset({"both", "all", "each", "every"})


def _quantified(toks: Sequence[Tok], ctx: _Ctx) -> tuple[int, int, list[Landmark]] | None:
    """'both reefs', 'all the wrecks', 'each of the three reefs', 'every landmark': the span of the phrase and
    the landmarks it names (in the scene's order); a count that does not match the scene is asked about."""
    words = [t.text for t in toks]
    for k, w in enumerate(words):
        if w not in _QUANTIFIERS:
            continue
        count: float | None = 2.0 if w == "both" else None
        j = k + 1
        while j < len(words) and (words[j] in {"of", "the", "these", "those", "two"} or toks[j].is_num):
            if toks[j].is_num:
                count = toks[j].num
            j += 1
        if j >= len(words) or words[j] not in lx.OBJECT_NOUNS:
            return None
        head = _canon(words[j])
        cands = [lm for lm in ctx.scene.landmarks if head == "*" or head in _landmark_words(lm)
                 or head in _words_of(lm.description)]
        if not cands:
            return None  # the resolver asks about the missing kind
        if count is not None and count != len(cands):
            raise _Clarify(f"There {'is' if len(cands) == 1 else 'are'} {len(cands)} {words[j]} in this scene, "
                           f"not {count:g}: {', '.join(lm.id for lm in cands)}. Which do you mean?")
        return k, j, cands
    return None


def _distribute(clauses: list[list[Tok]], ctx: _Ctx) -> list[list[Tok]]:
    """'visit each reef, photograph it, then come home': the orders after a quantified object that refer
    back to it ('it', 'them') are done for each of its landmarks in turn, not once for the last one. The
    quantified clause is written out per landmark, each followed by the orders that refer back."""
    out: list[list[Tok]] = []
    i = 0
    while i < len(clauses):
        clause = clauses[i]
        group = _quantified(clause, ctx) if any(t.text in _QUANTIFIERS for t in clause) else None
        j = i + 1
        while group is not None and j < len(clauses) and _refers_back(clauses[j], ctx):
            j += 1
        if group is None or j == i + 1:
            out.append(clause)
            i += 1
            continue
        k, end, cands = group
        for lm in cands:
            out.append([*clause[:k], Tok(lm.id), *clause[end + 1:]])
            out.extend([Tok("it") if t.text in {"them", "each"} else t for t in c] for c in clauses[i + 1:j])
        i = j
    return out


def _refers_back(clause: Sequence[Tok], ctx: _Ctx) -> bool:
    """An order whose object is only a pronoun ('photograph it', 'circle them twice'): no place of its own."""
    words = [t.text for t in clause]
    return bool(set(words) & {"it", "them"}) and _verb_class(words) is not None and not any(
        w in ctx.scene.ids() or w in lx.OBJECT_NOUNS or w in lx.HOME_WORDS or w in lx.CANYON_NOUNS for w in words)


def _article(word: str) -> str:
    return "an" if word[:1] in set("aeiou") else "a"


def _is_unknown(word: str, ctx: _Ctx) -> bool:
    """A word neither the interpreter nor the scene knows (a name, or a thing it has no word for)."""
    return word.isalpha() and len(word) > 2 and word not in ctx.keep and word not in ctx.scene_words


def _far_place(words: Sequence[str], ctx: _Ctx) -> str | None:
    """A far-off place by name: a known one ('hawaii', 'the bahamas'), or a name the scene does not know
    with a kind of geographic place ('rottnest island', 'the bay of biscay', 'sydney harbour')."""
    for k, w in enumerate(words):
        if w in lx.FAR_PLACES:
            return w.capitalize()
        nxt = words[k + 1] if k + 1 < len(words) else ""
        if (w, nxt) in lx.FAR_PLACE_PAIRS or (w == "new" and nxt.isalpha() and (
                nxt in lx.IMPOSSIBLE_PLACES or _is_unknown(nxt, ctx)) and nxt not in ctx.scene_words):
            return f"{w.capitalize()} {nxt.capitalize()}" if w != "the" else nxt.upper()
        if (w not in lx.GEO_NOUNS and w != "port") or w in ctx.scene_words:
            continue  # a port by its name ('Kochi port', 'the port of Spain'); 'to port' stays a side
        if k > 0 and (_is_unknown(words[k - 1], ctx) or words[k - 1] in lx.FAR_PLACES):
            return f"{words[k - 1].capitalize()} {w}"
        if words[k + 1:k + 2] == ["of"] and k + 2 < len(words) and _is_unknown(words[k + 2], ctx):
            return f"the {w} of {words[k + 2].capitalize()}"
    return None


# words after which a noun names the thing a clause is about ("the X", "past X", "a picture of X")
_OBJECT_CUES = frozenset({"the", "a", "an", "that", "this", "those", "these", "to", "towards", "toward", "past",
                          "around", "round", "near", "beside", "behind", "under", "over", "into", "onto", "for",
                          "of", "at", "by", "approach", "visit", "find", "locate"})


def _unknown_object(words: Sequence[str], ctx: _Ctx) -> str | None:
    """The thing a clause names that the scene does not have and no word of the vocabulary means ('the
    lighthouse', 'past the shipping container'), or a kind of geographic place ('the island'): the head
    noun of a phrase after a determiner or a preposition of place (its last word, not an adjective)."""
    for k, w in enumerate(words):
        if w not in _OBJECT_CUES:
            continue
        run: list[str] = []
        for x in words[k + 1:k + 4]:
            if not x.isalpha() or x in _SEQ_WORDS or x in _PHRASE_STOP:
                break
            run.append(x)
        while run and run[-1] in _TRAILING_MODIFIERS:
            run.pop()
        if run and (_is_unknown(run[-1], ctx) or (run[-1] in lx.GEO_NOUNS and run[-1] not in ctx.scene_words)):
            return run[-1]
    return None


_PHRASE_STOP = frozenset({"of", "to", "in", "on", "at", "by", "with", "for", "from", "into", "onto", "near", "past",
                          "towards", "toward", "through", "via", "the", "a", "an"})
_TRAILING_MODIFIERS = lx.SLOW_WORDS | lx.FAST_WORDS | frozenset(lx.REPEAT_WORDS) | frozenset({
    "again", "now", "please", "too", "also", "first", "next", "straight", "directly", "ahead", "forward"})


def _named_object(words: Sequence[str]) -> str | None:
    """The noun a clause names after its determiner ('circle the submarine' -> 'submarine'), if any."""
    for k, w in enumerate(words):
        if w not in {"the", "a", "an", "that", "this"}:
            continue
        phrase = []
        for x in words[k + 1:k + 4]:
            if not x.isalpha() or x in _FUNCTION_WORDS or x in lx.PRONOUNS or x in _SEQ_WORDS:
                break
            phrase.append(x)
        if phrase:
            return phrase[-1]
    return None


# words of a description that do not name the landmark on their own ("the seabed", "the area", "underwater")
_NOT_NAMING = (lx.AREA_NOUNS | lx.HOME_WORDS | lx.CANYON_NOUNS | lx.DOMAIN_HINTS | lx.FILLER_WORDS | lx.PRONOUNS
               | frozenset(lx.SPATIAL_ADJECTIVES) | frozenset(lx.DISTANCE_ADJECTIVES) | lx.SURFACE_NOUNS)
_RELATION_WORDS = frozenset({"nearest", "closest", "nearer", "closer", "furthest", "farthest", "further", "farther",
                             "next", "beside", "besides", "alongside", "near", "by"})
_RELATION_SIGN = {"next": -1.0, "beside": -1.0, "besides": -1.0, "alongside": -1.0, "by": -1.0}
_NOT_DESCRIPTIVE = frozenset(lx.VERBS) | lx.PRONOUNS | lx.NEGATIONS | {"one", "back", "over", "then", "there"}


def _relation_target(toks: Sequence[Tok], ctx: _Ctx) -> Landmark | None:
    """'the reef nearest the wreck', 'the reef furthest from the glider': a landmark picked by its
    distance to another one (not to the vehicle)."""
    scene = ctx.scene
    words = [t.text for t in toks]
    directional = _direction_target(toks, ctx)
    if directional is not None:
        return directional
    for k, w in enumerate(words):
        if w not in _RELATION_WORDS or k == 0:
            continue
        heads = [x for x in words[:k] if x in lx.OBJECT_NOUNS
                 or any(x in _landmark_words(lm) for lm in scene.landmarks)]
        rest = toks[k + 1:]
        if not heads and len(words) > k + 2 and words[k + 2] in {"to", "from"} and (
                words[k + 1] in lx.OBJECT_NOUNS or any(words[k + 1] in _landmark_words(lm) for lm in scene.landmarks)):
            # "the nearest reef to the glider", "the farthest reef from it": the relation before its head noun
            heads, rest = [words[k + 1]], toks[k + 2:]
        anchor_toks = [t for t in rest if t.text not in {"to", "from"}]
        one = not heads and _is_pronoun_one(toks, k)  # "the one nearest the wreck": no head noun
        if (not heads and not one) or not anchor_toks:
            continue
        if all((t.text in lx.PRONOUNS and t.text not in _SELF_WORDS) or t.text == "the" for t in anchor_toks):
            # "inspect the glider, then the reef closest to it": 'it' is the landmark named before
            last = scene.landmark(ctx.last_landmark) if ctx.last_landmark is not None else None
            if last is None:
                pronoun = next(t.text for t in anchor_toks if t.text in lx.PRONOUNS)
                raise _Clarify(f"Which place does '{pronoun}' stand for in '{w} {pronoun}'? No place has been named "
                               f"before it. Known objects: {_object_list(scene)}")
            anchor = _Target("landmark", landmark=last)
        elif {t.text for t in anchor_toks} & _SELF_WORDS:
            anchor = _Target("home")  # "the reef farther from home", "the reef closest to us": from the vehicle
        else:
            anchor = _resolve_target(anchor_toks, ctx, required=False)
        if anchor.kind == "home":
            a_id, a_pos = "", np.asarray(scene.position_ned_m, dtype=float)
        elif anchor.kind == "landmark" and anchor.landmark is not None:
            a_id, a_pos = anchor.landmark.id, anchor.landmark.position_ned_m
        else:
            continue
        sign = _RELATION_SIGN.get(w, float(lx.DISTANCE_ADJECTIVES.get(w, -1)))
        if one:
            return _pick_one_by_relation(w, sign, a_id, a_pos, ctx)
        head = _canon(heads[-1])
        cands = [lm for lm in scene.landmarks if lm.id != a_id and (
            head == "*" or head in _landmark_words(lm) or head in _words_of(lm.description))]
        if not cands:
            continue
        return max(cands, key=lambda lm: sign * float(np.linalg.norm(lm.position_ned_m[:2] - a_pos[:2])))
    return None


def _other_target(toks: Sequence[Tok], ctx: _Ctx) -> Landmark | None:
    """'go to the soft coral reef, then the other reef' / 'the other one': of the landmarks of the kind said (or,
    for 'one', of the kind named last), the one left when the others have been named; asked when that is not
    exactly one. None when the clause says no 'other' of an object ('the other side' is the canyon's exit)."""
    scene = ctx.scene
    words = [t.text for t in toks]
    for k, w in enumerate(words):
        if w != "other" or k == 0 or words[k - 1] not in {"the", "that"}:
            continue
        nxt = toks[k + 1] if k + 1 < len(toks) else None
        if nxt is not None and nxt.is_num and nxt.num == 1.0:
            nxt = None  # "the other one": the kind named last
        if nxt is not None and not nxt.is_punct and nxt.text not in _SEQ_WORDS:
            head = _canon(nxt.text)
            if nxt.text not in lx.OBJECT_NOUNS and not any(nxt.text in _landmark_words(lm) for lm in scene.landmarks):
                return None  # "the other side", "the other way"
        else:
            last = scene.landmark(ctx.last_landmark) if ctx.last_landmark is not None else None
            if last is None:
                raise _Clarify("Which one do you mean by 'the other one'? Nothing has been named before it. "
                               f"Known objects: {_object_list(scene)}")
            head = last.kind
        cands = [lm for lm in scene.landmarks if head == "*" or head == lm.kind or head in _landmark_words(lm)
                 or head in _words_of(lm.description)]
        named = [lm for lm in cands if lm.id in ctx.named]
        left = [lm for lm in cands if lm.id not in ctx.named]
        if named and len(left) == 1:
            return left[0]
        noun = nxt.text if nxt is not None else "one" if head == "*" else head.replace("_", " ")
        if not named:
            raise _Clarify(f"Which {noun} do you mean by 'the other {noun}'? None has been named before it: "
                           f"{_object_list(scene)}")
        raise _Clarify(f"Which {noun} do you mean by 'the other {noun}'? "
                       + ("All of them have been named already: " if not left else
                          f"{len(left)} remain: ") + "; ".join(f"{lm.id} ({_describe(lm, scene)})" for lm in left or cands))
    return None


def _is_pronoun_one(toks: Sequence[Tok], k: int) -> bool:
    """'the one nearest ...', 'the ones closest to ...': 'one' (a number by now) standing for a noun before
    the relation word at ``k``."""
    if k < 2 or toks[k - 2].text not in {"the", "that"}:
        return False
    t = toks[k - 1]  # the tokenizer has read 'one' and 'ones' as the number 1
    return t.is_num and t.num == 1.0


def _pick_one_by_relation(rel: str, sign: float, a_id: str, a_pos: np.ndarray, ctx: _Ctx) -> Landmark:
    """'the one nearest the wreck': among the kind the command has named ('there are two reefs, circle the one
    nearest the wreck'), or, when it names none, among the objects other than the anchor; asked when that does
    not single one out."""
    scene = ctx.scene
    anchor = scene.landmark(a_id) if a_id else None
    anchor_words = _landmark_words(anchor) if anchor is not None else frozenset()
    kinds = list(dict.fromkeys(
        _canon(x) for x in ctx.command_words if (x in lx.OBJECT_NOUNS or any(
            x in _landmark_words(lm) for lm in scene.landmarks)) and _canon(x) not in anchor_words
        and x not in {"thing", "things", "object", "objects", "one", "ones"}))
    kinds = [h for h in kinds if any(h in _landmark_words(lm) or h in _words_of(lm.description)
                                     for lm in scene.landmarks if lm.id != a_id)]
    where = f"{rel} {a_id or 'the vehicle'}"
    if len(kinds) > 1:
        raise _Clarify(f"Which one {where} do you mean: the {' or the '.join(kinds)}? "
                       f"Known objects: {_object_list(scene)}")
    cands = [lm for lm in scene.landmarks if lm.id != a_id and (
        not kinds or kinds[0] in _landmark_words(lm) or kinds[0] in _words_of(lm.description))]
    if not cands:
        raise _Clarify(f"Which one {where} do you mean? Known objects: {_object_list(scene)}")
    dist = sorted((sign * float(np.linalg.norm(lm.position_ned_m[:2] - a_pos[:2])), lm.id) for lm in cands)
    if len(dist) > 1 and abs(dist[-1][0] - dist[-2][0]) < 1.0:
        raise _Clarify(f"{dist[-1][1]} and {dist[-2][1]} are about as far from {a_id or 'the vehicle'}: "
                       f"which one do you mean?")
    best = scene.landmark(dist[-1][1])
    assert best is not None
    return best


_SELF_WORDS = frozenset({"home", "base", "start", "us", "me", "you", "vehicle", "auv", "here", "launch", "origin"})


def _direction_target(toks: Sequence[Tok], ctx: _Ctx) -> Landmark | None:
    """'the reef north of the glider', 'the rock to the east of the wreck': of the landmarks the head noun
    names, the one farthest that way from the anchor; a question when none lies that way."""
    scene = ctx.scene
    words = [t.text for t in toks]
    for k, w in enumerate(words):
        if w not in lx.COMPASS or w in lx.AMBIGUOUS_COMPASS or k + 1 >= len(words) or words[k + 1] != "of":
            continue
        heads = [x for x in words[:k] if x in lx.OBJECT_NOUNS
                 or any(x in _landmark_words(lm) for lm in scene.landmarks)]
        anchor_toks = list(toks[k + 2:])
        if not heads or not anchor_toks:
            continue
        if all(t.text in lx.PRONOUNS or t.text == "the" for t in anchor_toks) and ctx.last_landmark is not None:
            a = scene.landmark(ctx.last_landmark)
        else:
            target = _resolve_target(anchor_toks, ctx, required=False)
            a = target.landmark if target.kind == "landmark" else None
        if a is None:
            continue
        head = _canon(heads[-1])
        cands = [lm for lm in scene.landmarks if lm.id != a.id and (
            head == "*" or head in _landmark_words(lm) or head in _words_of(lm.description))]
        b = math.radians(lx.COMPASS[w])
        way = np.array([math.cos(b), math.sin(b)])
        ahead = [(float(way @ (lm.position_ned_m[:2] - a.position_ned_m[:2])), lm) for lm in cands]
        ahead = [(d, lm) for d, lm in ahead if d > 0.0]
        if not ahead:
            raise _Clarify(f"There is no {heads[-1]} {w} of {a.id}. Known objects: {_object_list(scene)}")
        return max(ahead, key=lambda x: x[0])[1]
    return None


_IRREGULAR = {"sank": "sunk", "sunken": "sunk", "broke": "broken", "lay": "lie", "lain": "lie", "drowned": "drown"}


def _stem(word: str) -> str:
    """A crude stem for matching descriptions: 'rusty' / 'rusting' / 'rusted' -> 'rust', 'sank' -> 'sunk'."""
    w = _IRREGULAR.get(word, word)
    for suffix in ("ing", "ed", "en", "y", "s"):
        if w.endswith(suffix) and len(w) - len(suffix) >= 3:
            return _IRREGULAR.get(w[: -len(suffix)], w[: -len(suffix)])
    return w


def _description_match(words: Sequence[str], scene: SceneSummary) -> Landmark | None:
    """'the sunken ship', 'the fishing boat', 'the rusting hull': the one landmark whose id, kind and
    description share at least two of the clause's words (parts of words count from 4 letters:
    'ship' in 'warship')."""
    content = {w for w in words if w not in _FUNCTION_WORDS and w not in _NOT_DESCRIPTIVE and w.isalpha()}
    if len(content) < 2:
        return None
    scored: list[tuple[int, str, Landmark]] = []
    for lm in scene.landmarks:
        vocab = {v for v in _landmark_words(lm) | _words_of(lm.description) if v not in _FUNCTION_WORDS}
        stems = {_stem(v) for v in vocab}
        score = sum(1 for w in content if w in vocab or _stem(w) in stems or (len(w) >= 4 and any(
            len(v) >= 4 and (w in v or v in w) for v in vocab)))
        scored.append((score, lm.id, lm))
    scored.sort(key=lambda x: (-x[0], x[1]))
    if scored and scored[0][0] >= 2 and (len(scored) == 1 or scored[1][0] < scored[0][0]):
        return scored[0][2]
    return None


def _canyon_part(words: Sequence[str]) -> str | None:
    ws = set(words)
    if ws & {"exit", "end", "outlet", "finish", "outflow"} or ("other" in ws and "side" in ws) or (
            "far" in ws and ("end" in ws or "side" in ws)):
        return "exit"
    if ws & {"entry", "entrance", "mouth", "beginning", "opening", "inlet"} or "start" in ws:
        return "entry"
    return None


def _disambiguate(cands: list[Landmark], toks: Sequence[Tok], ctx: _Ctx) -> Landmark:
    words = [t.text for t in toks]
    if len(cands) == 1:
        k = next((lx.ORDINALS[w] for w in words if w in lx.ORDINALS), 1)
        if k > 1 and not any(t.is_num for t in toks):
            # "inspect the second wreck" where there is one: not that one, silently; asked
            noun = next((w for w in words if w in lx.OBJECT_NOUNS), "object")
            raise _Clarify(f"There is only one {noun} in the scene summary: {cands[0].id} "
                           f"({_describe(cands[0], ctx.scene)}). Do you mean it?")
        return cands[0]
    # 'reef 2' / 'reef two' -> id ending in 2
    for i, t in enumerate(toks):
        if t.is_num and i > 0 and toks[i - 1].text in lx.OBJECT_NOUNS:
            n = str(int(t.num or 0))
            hit = [lm for lm in cands if lm.id.rstrip().split("_")[-1] == n or lm.id.endswith(n)]
            if len(hit) == 1:
                return hit[0]
    # descriptive words that tell candidates apart
    desc_hits = None
    for w0 in words:
        w = _ADJ_SYNONYMS.get(w0, w0)
        if w in _FUNCTION_WORDS or w in lx.OBJECT_NOUNS or w in lx.SPATIAL_ADJECTIVES or w in lx.DISTANCE_ADJECTIVES:
            continue
        hit = [lm for lm in cands if w in _words_of(lm.description) or w in _words_of(lm.id)]
        if 0 < len(hit) < len(cands):
            desc_hits = hit if desc_hits is None else [lm for lm in desc_hits if lm in hit]
    if desc_hits and len(desc_hits) == 1:
        return desc_hits[0]
    pool = desc_hits or cands
    side = _side(words)
    if side is not None:
        # 'the left one', 'the reef on the right': to port / starboard of the vehicle's heading
        h = math.radians(ctx.scene.heading_deg)
        p0 = ctx.scene.position_ned_m

        def lateral(lm: Landmark) -> float:
            d = lm.position_ned_m - p0
            return -math.sin(h) * float(d[0]) + math.cos(h) * float(d[1])

        return max(pool, key=lambda lm: lateral(lm) if side == "right" else -lateral(lm))
    for w in words:
        if w in lx.SPATIAL_ADJECTIVES:
            axis, sign = lx.SPATIAL_ADJECTIVES[w]
            return max(pool, key=lambda lm: sign * float(lm.position_ned_m[axis]))
        if w in lx.DISTANCE_ADJECTIVES:
            sign = lx.DISTANCE_ADJECTIVES[w]
            pos = ctx.scene.position_ned_m
            return max(pool, key=lambda lm: sign * float(np.linalg.norm(lm.position_ned_m - pos)))
        if w in lx.ORDINALS:
            ordered = sorted(pool, key=lambda lm: lm.id)
            k = lx.ORDINALS[w]
            if k == -1 or k <= len(ordered):
                return ordered[k - 1] if k > 0 else ordered[-1]
            # "inspect the second wreck" with one wreck: not the one there is, silently; asked
            noun_k = next((x for x in words if x in lx.OBJECT_NOUNS), "object")
            raise _Clarify(f"There is no {w} {noun_k}: the scene has {len(ordered)} ("
                           + "; ".join(f"{lm.id} ({_describe(lm, ctx.scene)})" for lm in ordered)
                           + "). Which one do you mean?")
    if len(pool) == 1:
        return pool[0]
    # listed in id order, the order "the first / second one" counts in
    options = "; ".join(f"{lm.id} ({_describe(lm, ctx.scene)})" for lm in sorted(pool, key=lambda lm: lm.id))
    noun = next((w for w in words if w in lx.OBJECT_NOUNS), "object")
    raise _Clarify(f"There are {len(pool)} matches for '{noun}': {options}. Which one do you mean?")


_ADJ_SYNONYMS = {"big": "large", "huge": "large", "bigger": "large", "biggest": "large", "largest": "large",
                 "little": "small", "tiny": "small", "smaller": "small", "smallest": "small", "wooden": "wooden",
                 "tallest": "tall", "high": "tall"}
_FUNCTION_WORDS = frozenset({"the", "a", "an", "to", "of", "at", "in", "on", "by", "and", "go", "move", "one",
                             "that", "this", "with", "for", "near", "towards", "toward", "into", "then", "please"})


def _describe(lm: Landmark, scene: SceneSummary) -> str:
    d = lm.position_ned_m - scene.position_ned_m
    dist = math.hypot(float(d[0]), float(d[1]))
    b = _bearing_deg(scene.position_ned_m, lm.position_ned_m)
    names = ("north", "northeast", "east", "southeast", "south", "southwest", "west", "northwest")
    where = f"{dist:.0f} m {names[int((b + 22.5) // 45) % 8]}, {float(lm.position_ned_m[2]):.0f} m deep"
    return f"{lm.description}, {where}" if lm.description else where


def _object_list(scene: SceneSummary) -> str:
    items = [f"{lm.id} ({lm.kind})" for lm in scene.landmarks] + [f"{r.id} ({r.kind})" for r in scene.regions]
    return ", ".join(items) if items else "none"


def _target_position(t: _Target) -> np.ndarray | None:
    if t.landmark is not None:
        return t.landmark.position_ned_m
    if t.region is not None:
        return t.region.entry_ned_m if t.part != "exit" else t.region.exit_ned_m
    return None


def _bearing_deg(a: np.ndarray, b: np.ndarray) -> float:
    return math.degrees(math.atan2(float(b[1] - a[1]), float(b[0] - a[0]))) % 360.0


def _capabilities() -> str:
    return ("I can: move forward [distance], turn left/right [angle], dive or rise to a depth, surface, look "
            "(perception), check for obstacles, take photos, go to or inspect a named object, survey an area, "
            "navigate through the canyon and return home.")


# the function words of the scene's descriptions ('gas pipeline on the seabed'): not words about the mission
_DESCRIPTION_GLUE = frozenset("the and of on with for its from that this has are was only known into near off "
                              "one".split())
_QUESTION_OPENERS = frozenset({"who", "what", "when", "where", "why", "how", "did", "does", "is", "are", "was",
                               "were", "which", "whose", "whom"})


_NP_GLUE = frozenset({"the", "a", "an", "that", "this", "first", "then", "next", "one", "and", "finally", "lastly",
                      "old", "big", "small", "little", "large", "soft", "hard", "tall", "yellow", "wooden", "sunken",
                      "rusty", "rusting", "brain", "marker", "gas"})


def _noun_phrase_only(toks: Sequence[Tok], ctx: _Ctx) -> bool:
    """The clause names a thing and says nothing else: 'the navy ship', 'first the buoy', 'the soft coral one',
    'reef 2', 'the second reef' (no verb, side, compass point or quantity with a unit)."""
    words = [t.text for t in toks if not t.is_punct]
    if not words or not any(w in lx.OBJECT_NOUNS or w in ctx.scene_words for w in words):
        return False
    for k, t in enumerate(toks):
        if t.is_punct:
            continue
        if t.is_num:
            if k + 1 < len(toks) and toks[k + 1].text in _UNIT_WORDS:
                return False
            continue
        w = t.text
        if not (w in _NP_GLUE or w in lx.OBJECT_NOUNS or w in ctx.scene_words or w in lx.ORDINALS):
            return False
    return True


_PLACE_ACTIONS = frozenset({"photo", "inspect", "look", "survey", "check"})


def _next_acts_there(ctx: _Ctx) -> bool:
    """The next clause is an order done where the vehicle is, with no object of its own ('take a picture')."""
    nxt = ctx.next_words
    if not nxt or (_verb_class(nxt) not in _PLACE_ACTIONS and not (
            any(w in lx.CAMERA_NOUNS for w in nxt) and all(
                w in lx.CAMERA_NOUNS or w in {"a", "an", "some", "few", "more", "the"} for w in nxt))):
        return False  # ('the wreck (photos)': a bare 'photos' is done there too)
    return not any(w in lx.OBJECT_NOUNS or w in ctx.scene_words or w in lx.PRONOUNS or w in lx.CANYON_NOUNS
                   for w in nxt if w not in lx.CAMERA_NOUNS)


def _next_acts_on_it(ctx: _Ctx) -> bool:
    """The next clause is an order on the place just named by a pronoun, with no object of its own ('then the
    pinnacle, survey that too': 'that' is the pinnacle, so the bare place before it is the journey there)."""
    nxt = ctx.next_words
    if not nxt or _verb_class(nxt) is None or not set(nxt) & {"it", "that", "there", "this"}:
        return False
    return not any(w in lx.OBJECT_NOUNS or w in ctx.scene_words or w in lx.CANYON_NOUNS or w in lx.HOME_WORDS
                   for w in nxt if w not in lx.CAMERA_NOUNS)
