"""The offline interpreter's small core types and shared word sets.

The parse context (:class:`_Ctx`), a resolved place (:class:`_Target`), a heading and a relative depth, the
two signals a stage raises (:class:`_Clarify`: a question back; :class:`_Refuse`: a refusal with its kind),
and the word sets that several stages share (sequence words, prepositions, clause openers, units, limits).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from oceanchat.language import lexicon as lx
from oceanchat.language.scene import Landmark, Region, SceneSummary

MAX_TASKS = 200


class _Clarify(Exception):
    def __init__(self, question: str) -> None:
        super().__init__(question)
        self.question = question


REFUSAL_KINDS = ("unsafe", "impossible", "out of domain")


class _Refuse(Exception):
    """``kind``: why it is refused: ``unsafe`` (would harm the vehicle or others), ``impossible`` (beyond
    what the vehicle or its envelope can do) or ``out of domain`` (not about piloting the vehicle)."""

    def __init__(self, reason: str, kind: str = "impossible") -> None:
        super().__init__(reason)
        self.reason = reason
        self.kind = kind


@dataclass(frozen=True)
class _Heading:
    """Placeholder: turn to an absolute heading (degrees clockwise from north); ``side`` when the turn's
    direction was said ('come left to 270'), else the shorter way."""

    heading_deg: float
    label: str
    side: str | None = None


@dataclass(frozen=True)
class _RelDepth:
    """Placeholder: change depth by ``delta_m`` (positive is deeper)."""

    delta_m: float


@dataclass
class _Ctx:
    scene: SceneSummary
    last_landmark: str | None = None
    prev_verb: str | None = None
    prev_steps: list[Any] = field(default_factory=list)
    constraints: dict[str, Any] = field(default_factory=dict)
    no_go: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    #: ids of the number tokens whose value went into the goal (the "every quantity is used" invariant)
    used: set[int] = field(default_factory=set)
    #: a depth phrase of a clause that had no task of its own ("at 30 m, go through the canyon")
    pending_depth_m: float | None = None
    #: the words the interpreter knows (vocabulary and ordinary English) and the scene's own words
    keep: frozenset[str] = frozenset()
    scene_words: frozenset[str] = frozenset()
    #: the tasks of the clauses before this one in its block (what a trailing 'repeat 3 times' repeats)
    block_so_far: list[Any] = field(default_factory=list)
    #: a landmark announced as the topic of what follows ("start with the glider: inspect it")
    topic: str | None = None
    #: the words of the clause after this one in its block ("the navy ship, circle it": 'circle it')
    next_words: list[str] = field(default_factory=list)
    #: the whole command's words, the story before the order included ("there are two reefs, circle the one
    #: nearest the wreck": the kind 'the one' stands for)
    command_words: tuple[str, ...] = ()
    #: every landmark the orders so far have named, in order ('the other reef': the one of two not yet named)
    named: list[str] = field(default_factory=list)

    def __setattr__(self, name: str, value: Any) -> None:
        # each landmark the orders name is recorded as it becomes the one named last
        if name == "last_landmark" and value is not None and "named" in self.__dict__ and value not in self.named:
            self.named.append(value)
        object.__setattr__(self, name, value)


@dataclass(frozen=True)
class _Target:
    kind: str  # landmark | canyon | home | surface | area | impossible | deep | none
    landmark: Landmark | None = None
    region: Region | None = None
    part: str | None = None  # canyon: entry | exit | None
    word: str = ""
    depth_m: float = 0.0


_SEQ_WORDS = {"then", "and", "but", "while", "afterwards", "afterward", "next", "finally", "lastly", "subsequently"}
_PREPS_TO = {"to", "towards", "toward", "into", "at", "near", "by", "onto", "for", "until", "till"}
_PREPS_THROUGH = {"through", "thru", "across", "along", "via", "down", "up", "over", "past", "inside", "within"}
# words that open a clause without meaning anything ("could you", "I want to", "so", "well")
_CLAUSE_OPENERS = frozenset({"can", "could", "would", "will", "you", "i", "want", "need", "like", "to", "we", "let's",
                             "lets", "us", "should", "must", "i'd", "now", "auv", "vehicle", "ecomapper", "robot",
                             "hey", "then"}) | (lx.LEADING_FILLERS - {"right"})
# a constraint clause may follow its task without a comma: "go through the canyon without going deeper
# than 60 m", "survey the wreck keeping above 10 m"
_LIMIT_OPENERS = frozenset({"keep", "stay", "remain", "hold", "maintain"})
_LIMIT_FOLLOWERS = frozenset({"above", "below", "under", "deeper", "shallower", "beneath", "over", "between",
                              "within", "clear", "away", "at", "no", "less", "more", "out", "off", "back", "from"})
# words a verb-less run-on clause may hold ("fwd 10 m", "left 90", "20 m more"): anything else is asked about
_BARE_OK = (lx.FORWARD_WORDS | lx.LEFT_WORDS | lx.RIGHT_WORDS | frozenset(lx.COMPASS) | frozenset(lx.LENGTH_UNITS)
            | frozenset(lx.ANGLE_UNITS) | frozenset(lx.SPEED_UNITS) | frozenset(lx.REPEAT_WORDS) | frozenset({
                "more", "another", "further", "again", "by", "a", "an", "the", "then", "and", "to", "heading",
                "bearing", "course", "due", "opposite", "around", "round", "quarter", "half", "deeper", "down", "up",
                "shallower", "higher", "lower",
                "times",
                "x", "of", "about", "roughly", "approximately", "exactly", "some", "extra", "at", "speed", "depth",
                "steps", "step", "one", "hand", "side", "degrees", "in", "direction", "towards", "toward", "face",
                "change", "set", "adjust", "alter", "new", "it", "your",
                # helm orders without a verb: "hard to port", "hard over to starboard", "helm left 20"
                "hard", "helm", "rudder", "over"}))
# words that ask to fly through or across something (a route feature must then be named and known)
_TRAVERSE = frozenset({"transit", "cross", "traverse", "through", "across", "thru"})
# the words of such a command that are not the feature's name
_TRAVERSE_KNOWN = lx.COMMON_WORDS | lx.DOMAIN_HINTS | _TRAVERSE | lx.ENTRY_WORDS | lx.EXIT_WORDS | lx.SEQUENCE_FILLERS
_ABBREV = {"lft": "left", "lt": "left", "rt": "right", "rgt": "right", "stbd": "starboard", "hdg": "heading", "fwd": "forward", "thru": "through", "fwrd": "forward",
           "pic": "picture", "pics": "pictures", "foto": "photo", "fotos": "photos", "pls": "please",
           "piccy": "picture", "piccies": "pictures", "pix": "pictures", "ur": "your", "u": "you", "yr": "your",
           "nxt": "next", "thn": "then", "rtn": "return", "chk": "check", "svy": "survey", "srfc": "surface",
           "insp": "inspect", "srv": "survey", "srvy": "survey", "photog": "photograph",
           "plz": "please", "2x": "twice", "3x": "thrice", "deg": "degrees", "metre": "metres",
           "keeping": "keep", "staying": "stay", "remaining": "remain", "holding": "hold", "maintaining": "maintain"}


# --- whole-command passes: fillers, safety, envelope, repetition blocks, the used-quantity check -----

_PAD_WORDS = frozenset({"and", "then", "but", "also", "so", "now", "just", "while", "the", "a", "an", "all",
                        "of", "that", "do", "it", "go", "at"}) | lx.SEQUENCE_FILLERS | (lx.LEADING_FILLERS - {"right"})
_UNIT_WORDS = frozenset(lx.LENGTH_UNITS) | frozenset(lx.ANGLE_UNITS) | frozenset(lx.SPEED_UNITS) | frozenset(
    lx.TIME_UNITS)
_LIMIT_NOUN_WORDS = frozenset({"max", "maximum", "minimum", "limit", "ceiling", "under", "below", "above", "over",
                               "least", "most", "deeper", "shallower", "altitude"})
_LIMIT_WORDS = frozenset({"exceed", "exceeding", "than", "max", "maximum", "limit", "under", "below", "beyond",
                          "past", "above", "over", "within", "upto"})
_HEDGES = frozenset({"about", "around", "roughly", "approximately", "approx", "circa", "ca", "some", "maybe",
                     "like", "nearly", "almost"})
_DEPTH_NOT_AFTER = frozenset({"radius", "spacing", "apart", "intervals", "interval", "altitude", "above", "off",
                              "from", "away", "range", "distance", "standoff", "wide", "long", "square", "by", "x",
                              "lines", "lanes", "tracks", "separation", "high", "tall", "across", "further", "farther", "more", "deeper", "shallower", "ahead", "forward", "behind",
                              "before", "past", "beyond", "short", "circle", "diameter"})
