"""Which action a clause asks for: its verb class ('go', 'turn', 'survey', 'photo' ...), read from the verb
and, where there is none, from the nouns ('a photo of the wreck', 'a lap of the reef').
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

from oceanchat.language import lexicon as lx
from oceanchat.language.offline.core import _SEQ_WORDS

# a camera word in front of a survey word makes a kind of survey ("photo survey", "imaging survey", "photo mosaic")
_PHOTO_MODIFIERS = lx.CAMERA_NOUNS | frozenset({"photographic", "photogrammetric", "photogrammetry", "camera",
                                                "imaging", "visual", "optical", "video"})
_SURVEY_HEADS = frozenset({"mosaic", "mosaics", "transect", "transects", "sweep", "grid"})
_SERIAL_CLASSES = frozenset({"inspect", "survey", "photo", "look", "check", "take", "reach"})
_VERB_SKIP = {"do", "take", "have", "make", "get", "keep", "perform", "execute", "come", "go", "pull", "conduct",
              "undertake"}


# verbs that are also place nouns: 'the Kavaratti bank', 'go to the bank' (not a turn)
_PLACE_VERBS = frozenset({"bank", "wheel"})


def _noun_use(ws: Sequence[str], i: int) -> bool:
    """``ws[i]`` is a verb of _PLACE_VERBS used as a noun: after an article, 'to' or a name, and not followed by
    a side or an amount ('bank left 20' is a turn)."""
    if ws[i] not in _PLACE_VERBS or i == 0:
        return False
    prev, nxt = ws[i - 1], (ws[i + 1] if i + 1 < len(ws) else "")
    if nxt in lx.LEFT_WORDS or nxt in lx.RIGHT_WORDS or nxt[:1].isdigit() or nxt in {"hard", "sharply", "gently"}:
        return False
    return prev in {"the", "a", "an", "to", "that", "this", "of"} or (
        prev.isalpha() and prev not in lx.VERBS and prev not in _SEQ_WORDS and prev not in lx.COMMON_WORDS)


def _verb_class(words: Sequence[str]) -> str | None:
    """The clause's verb class, looking through light verbs ('take a photo', 'do a survey')."""
    ws = list(words)
    if any(a in _PHOTO_MODIFIERS and (lx.VERBS.get(b) == "survey" or b in _SURVEY_HEADS)
           for a, b in itertools.pairwise(ws)):
        return "survey"  # "a photo survey of the wreck", "a photographic survey": the head noun is the survey
    for i, w in enumerate(ws):
        if w not in lx.VERBS or lx.VERBS[w] == "filler" or _noun_use(ws, i):
            continue
        cls = lx.VERBS[w]
        rest = ws[i + 1:]
        if w in {"go", "come"} and rest[:1] and rest[0] in {"have", "get", "grab"}:
            inner = _verb_class(rest)
            if inner in {"inspect", "look", "photo", "survey", "check"}:
                return inner  # "go have a look at the glider", "go get a photo of the rock"
        if w in {"get", "make", "do", "fire", "snag", "nab", "bag", "have"} and any(
                x in lx.CAMERA_NOUNS for x in rest[:3]) and not any(lx.VERBS.get(x) == "survey" for x in rest[:5]):
            return "photo"  # "get some pics", "make photo" (a photo said as in German or Dutch), "fire off a shot"
        if w in {"take", "grab"}:
            if any(x in lx.CAMERA_NOUNS for x in rest[:4]):
                return "photo"
            if "look" in rest[:4]:
                return "inspect" if any(x in {"at", "closer"} for x in rest) else "look"
            if rest[:1] in (["me"], ["us"], ["her"], ["him"]) or rest[:2] in (
                    ["the", "vehicle"], ["the", "auv"], ["the", "sub"], ["the", "robot"]):
                return "go"  # "take us / her / the vehicle through the canyon"
            if w == "take" and any(x in lx.CANYON_NOUNS for x in rest[:3]):
                return "go"  # "take the canyon", "take the gorge at 20 m": the route through it
            continue
        if w in {"make", "do", "perform", "have", "execute", "hang", "pull"}:
            if any(x in {"turn", "uturn"} or x in lx.LEFT_WORDS or x in lx.RIGHT_WORDS for x in rest[:4]):
                return "turn"
            if rest[:1] in (["a"], ["an"]) and rest[1:2] in (["90"], ["180"], ["270"], ["360"]):
                return "turn"  # "do a 180", "pull a 90 to port": a turn by that angle
            if w == "pull" and rest[:1] == ["up"]:
                return "rise"  # "pull up to 5 m"
            if rest[:2] == ["your", "way"] or rest[:2] == ["its", "way"]:
                return "go"
            if w == "make" and (rest[:1] in (["for"], ["towards"], ["toward"], ["tracks"], ["haste"])
                                or rest[:3] == ["a", "beeline", "for"] or rest[:3] == ["a", "run", "for"]):
                return "go"  # "make for the buoy", "make a beeline for the wreck"
            continue
        if w in {"swing", "stop", "drop", "pop", "call", "nip", "swoop"} and rest[:1] in (["by"], ["past"], ["in"]) \
                and len(rest) > 1:
            return "go"  # "swing by the buoy", "stop by the wreck", "drop in at the rock": a visit
        if w in {"run", "conduct", "start", "begin", "launch"} and rest[:1] in (["a"], ["an"], ["another"]):
            named = next((lx.VERBS[x] for x in rest[1:4] if lx.VERBS.get(x) in {"survey", "photo", "inspect", "look"}),
                         None)
            if named is not None:
                return named  # "run a lawnmower survey", "conduct an inspection": the action the noun names
        if w == "steer" and rest[:1] and (rest[0] in lx.LEFT_WORDS or rest[0] in lx.RIGHT_WORDS):
            return "turn"  # "steer left 45 degrees" is a turn, not "X left" (turn then move)
        if w in {"come", "pull"} and rest[:1] == ["up"]:
            return "rise"
        helm_side = bool(rest) and (rest[0] in lx.LEFT_WORDS or rest[0] in lx.RIGHT_WORDS)
        helm_heading = rest[:1] in (["to"], ["onto"], ["round"], ["around"]) and bool(
            set(rest[1:4]) & {"heading", "bearing", "course"})
        if w in {"come", "steer", "alter"} and (helm_side or helm_heading):
            return "turn"  # helm orders: "come left 20 degrees", "come to heading 135", "come round to course 270"
        if w in {"come", "go", "head", "swim", "move", "get"} and rest[:1] == ["back"] and rest[1:2] in (
                ["up"], ["down"]) and not set(rest[2:]) & lx.HOME_WORDS:
            return "rise" if rest[1] == "up" else "dive"  # "come back up to 10 m": a depth, not a move astern
        if w in {"come", "go", "head", "turn", "swim", "move", "get"} and rest[:1] == ["back"]:
            return "turn" if w == "turn" else "go"
        if w in {"go", "come"} and rest[:1] == ["and"] and len(rest) > 1 and rest[1] in lx.VERBS \
                and rest[1] not in _VERB_SKIP:
            return _verb_class(rest[1:])  # "go and survey the wreck"
        if w in {"go", "come"} and rest[:1] and rest[0] in lx.VERBS and (rest[0] not in _VERB_SKIP or rest[0] == "take") \
                and lx.VERBS[rest[0]] in _SERIAL_CLASSES:
            return _verb_class(rest)  # "go check out the wreck", "go take a photo"
        if w in {"come", "go", "head"} and rest[:1] == ["home"]:
            return "return"
        if w == "look" and rest[:1] in (["at"], ["over"]):
            return "inspect"
        if w == "check" and "out" in rest[:4]:
            return "inspect"  # "check out the wreck", "check that one out"
        if w == "home" and i > 0:
            continue
        if w in {"surface"} and i > 0 and ws[i - 1] in {"the", "to"}:
            return "go" if i == 1 else _verb_class(ws[:i - 1]) or "surface"
        if w == "depth" and i > 0:
            continue
        if w in _VERB_SKIP:
            # a light verb: prefer a content verb later in the clause ("get to", "keep going")
            later = [lx.VERBS[x] for k, x in enumerate(rest, i + 1) if x in lx.VERBS and x not in _VERB_SKIP
                     and lx.VERBS[x] not in {"filler", "return"} and x not in {"depth", "record", "home"}
                     and not _noun_use(ws, k)]
            if w in {"go", "come"} and later and later[0] in {"dive", "rise", "surface", "return", "turn"}:
                return later[0]
            if w in {"get", "make"} and later and rest[:1] in (["a"], ["an"], ["some"]) and later[0] in {
                    "survey", "photo", "inspect", "look"}:
                return later[0]  # "get a survey of the wreck going": the action the noun names
            if w in {"go", "come", "get", "keep", "make"}:
                return "go"
            if later:
                return later[0]
            continue
        return cls
    return None
