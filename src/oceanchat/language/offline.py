"""The offline interpreter: a deterministic semantic parser from English commands to a :class:`Goal`.

Pipeline: tokenizer (normalisation, spelling correction against the vocabulary and the scene's
words, number words) -> sequence split (``X and Y``, ``X then Y``, ``X, Y`` keep order; ``X after Y``
puts Y first; ``after X, Y`` keeps order) -> one clause at a time: repetition suffix (``twice``,
``thrice``, ``N times``), verb class, quantities with units, direction modifiers, and a reference
resolver against the scene -> expansion into the ordered task list -> compass headings turned into
relative turns using the running heading -> end state, start state and action set -> grounding.

Manoeuvre grammar (a SCAN-like composition; "X" is any action):

* ``turn left|right [A]`` (A defaults to 90°); ``turn around`` (no side) is a U-turn (turn right 180°);
  ``turn opposite left`` = turn left twice; ``turn around left`` = turn left four times;
* ``X left`` = turn left 90°, then X; ``X opposite left`` = turn left twice, then X;
  ``X around left`` = four times (turn left, then X);
* ``X twice`` / ``thrice`` / ``N times`` binds tighter than ``and`` / ``then`` / ``after``.

Depth phrases: ``dive to D`` / ``rise to D`` are absolute depths, ``dive D deeper``, ``descend by D``,
``rise by D`` and a bare ``descend D`` are relative to the running depth.

Nothing is silently dropped (issue #12): a depth phrase ("at 35 m", "at a depth of 25 m") attaches to
its clause's travelling task as ``depth_m``; constraint clauses ("without going deeper than 60 m",
"keeping above 10 m", "at two knots") go to the goal's constraints; an out-of-envelope quantity is
refused wherever it sits; and every number with a unit must have gone into the goal, or the answer is
a question naming the part not understood. Refusals start with their kind: ``unsafe:``,
``impossible:`` or ``out of domain:``.
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from oceanchat.language import lexicon as lx
from oceanchat.language.goal import (
    NAVIGATION_ACTIONS,
    PRIMITIVE_ACTIONS,
    ChangeDepth,
    Check,
    Circle,
    Constraints,
    EndState,
    Goal,
    GoalKind,
    GoToLandmark,
    GoToPosition,
    InspectObject,
    MoveForward,
    Perception,
    ReturnHome,
    StartState,
    Surface,
    SurveyArea,
    TakePhoto,
    TransitCanyon,
    TurnLeft,
    TurnRight,
)
from oceanchat.language.scene import Landmark, Region, SceneSummary
from oceanchat.language.tokens import Speller, Tok, base_vocabulary, tokenize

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
           "nxt": "next", "thn": "then", "rtn": "return",
           "insp": "inspect", "srv": "survey", "srvy": "survey", "photog": "photograph",
           "plz": "please", "2x": "twice", "3x": "thrice", "deg": "degrees", "metre": "metres",
           "keeping": "keep", "staying": "stay", "remaining": "remain", "holding": "hold", "maintaining": "maintain"}


class OfflineInterpreter:
    """Deterministic natural-language -> :class:`Goal` parser (no network). Thread-safe: all state of
    one call lives in a per-call context; the speller built here is read-only."""

    name = "offline"

    def __init__(self) -> None:
        vocab = base_vocabulary()
        # the abbreviations are kept as written (then expanded): 'foto' had become the unit 'foot'
        self._speller = Speller(vocab, keep=lx.COMMON_WORDS | lx.ENGLISH_WORDS | frozenset(_ABBREV),
                                short_targets=lx.SHORT_ORDER_WORDS, sound_targets=lx.OBJECT_NOUNS)
        # every word the interpreter has a meaning for: a word outside it (and the scene) names an unknown thing
        self._known = self._speller.vocabulary | lx.COMMON_WORDS | lx.DOMAIN_HINTS | frozenset(_ABBREV)
        self._scene_spellers: dict[frozenset[str], Speller] = {}

    # -- public -------------------------------------------------------------------------------------
    def parse(self, command: str, scene: SceneSummary) -> Goal:
        """Interpret ``command`` in ``scene``. Input checks are the caller's job (see ``interpret``)."""
        scene_words = _scene_words(scene)
        toks = tokenize(command, self._speller, protected=scene_words, first=self._scene_speller(scene_words))
        toks = [Tok(_ABBREV.get(t.text, t.text), t.num) if t.num is None else t for t in toks]
        command_words = tuple(t.text for t in toks)
        toks = _conditions(_compounds(_apply_corrections(_drop_backstory(_drop_fillers(_drop_list_numbers(toks)), scene_words))))
        ctx = _Ctx(scene=scene, keep=self._known, scene_words=scene_words, command_words=command_words)
        words = [t.text for t in toks]
        try:
            _check_unsafe(toks, scene)
            _check_manipulation(toks)
            _check_out_of_water(toks)
            quantity = any(t.is_num and i + 1 < len(toks) and toks[i + 1].text in _UNIT_WORDS - set(lx.TIME_UNITS)
                           for i, t in enumerate(toks)) or _course_number(toks) is not None  # "keep at 20 m"
            if not quantity and _is_question(words) and _verb_class(words) != "turn" and not any(
                    w in lx.DOMAIN_HINTS or (w in scene_words and w not in _DESCRIPTION_GLUE) for w in words) and any(
                    w.isalpha() and w not in self._known for w in words):
                # "did India win the test match yesterday?", "who won the cricket": a question about something
                # else, off-topic (a question about earlier missions is asked back)
                raise _Refuse(_offtopic_reason(command), "out of domain")
            if not quantity and not any(w in lx.DOMAIN_HINTS or w in scene_words for w in words) \
                    and _verb_class(words) != "turn":  # "do a 180"
                if _is_vague(words):
                    raise _Clarify(_vague_question(words))
                if _asks_to_repeat(words):
                    raise _Clarify("There is nothing to repeat yet: this is the first order. What should the "
                                   "vehicle do? " + _capabilities())
                deixis = set(words) & {"there", "yonder", "thither"}
                if deixis and _verb_class(words) == "go":
                    # "take me there", "take us there": a journey to a place not named, a question
                    raise _Clarify(f"Where do you mean by '{sorted(deixis)[0]}'? Known objects: "
                                   f"{_object_list(scene)}")
                raise _Refuse(_offtopic_reason(command), "out of domain")
            _check_envelope_anywhere(toks, scene)
            if _is_vague(words):
                raise _Clarify(_vague_question(words))
            steps: list[Any] = []
            nouns = _scene_nouns(scene)
            for reps, block in _repeat_blocks(toks):
                block_steps: list[Any] = []
                clauses = _distribute(_split_sequence(block, nouns), ctx)
                for k_clause, clause in enumerate(clauses):
                    if not clause:
                        continue
                    ctx.next_words = [t.text for t in clauses[k_clause + 1]] if k_clause + 1 < len(clauses) else []
                    held = _hold_depth(clause, ctx) if any(isinstance(t, _DEPTH_CAPABLE) for t in block_steps) else None
                    if held is not None:
                        # "survey the wreck, maintaining 20 m": the depth to hold during the task before it
                        block_steps = _attach_depth(block_steps, held, from_end=True)
                        continue
                    ctx.block_so_far = block_steps
                    block_steps.extend(self._clause(clause, ctx))
                    if len(steps) + len(block_steps) * reps > MAX_TASKS:
                        raise _Refuse(f"the command expands to more than {MAX_TASKS} tasks; split it into shorter "
                                      "missions")
                steps.extend(block_steps * reps)
            if ctx.pending_depth_m is not None:
                steps = _attach_depth(steps, ctx.pending_depth_m, from_end=True)
                ctx.pending_depth_m = None
            if not steps:
                raise _Clarify("What should the vehicle do? I understood only constraints, not an action. "
                               + _capabilities())
            if ctx.topic is not None and not any(ctx.topic in (getattr(t, "landmark_id", None),
                                                               getattr(t, "target_id", None)) for t in steps):
                raise _Clarify(f"What should the vehicle do at the {ctx.topic}? " + _capabilities())
            _check_all_used(toks, ctx)
            tasks = _collapse_repeats(_resolve_relative(steps, scene))
            if not tasks:
                raise _Clarify("I could not turn that into any vehicle action. " + _capabilities())
        except _Refuse as r:
            return Goal.refusal(f"{r.kind}: {r.reason}",
                                reasoning="offline interpreter: " + "; ".join(ctx.notes) if ctx.notes else None)
        except _Clarify as c:
            return Goal.clarification(c.question)
        constraints = Constraints(no_go_ids=sorted(set(ctx.no_go)), **ctx.constraints)
        return build_goal(tasks, scene, constraints, reasoning="; ".join(ctx.notes) or None)

    def _scene_speller(self, scene_words: frozenset[str]) -> Speller:
        """The scene's own words ('glider', 'warship'), tried before the base vocabulary on a word neither
        knows, so that 'the glidr' is the glider and not 'glide'."""
        key = frozenset(scene_words)
        speller = self._scene_spellers.get(key)
        if speller is None:
            nouns = scene_words & frozenset(lx.OBJECT_NOUNS)
            speller = Speller(scene_words, short_targets=nouns, sound_targets=nouns)
            if len(self._scene_spellers) < 64:
                self._scene_spellers[key] = speller
        return speller

    # -- clauses ------------------------------------------------------------------------------------
    def _clause(self, toks: list[Tok], ctx: _Ctx) -> list[Any]:
        """One clause: its depth phrase ("at 35 m", "at a depth of 25 m") is taken out first and attached
        to the clause's travelling task; a clause that is only a depth phrase waits for the next task."""
        depth, toks = _extract_depth_phrase(toks, ctx)
        if depth is not None and all(t.text in _PAD_WORDS or t.is_punct for t in toks):
            ctx.pending_depth_m = depth
            return []
        steps = self._clause_body(toks, ctx)
        if ctx.pending_depth_m is not None and steps:
            steps = _attach_depth(steps, ctx.pending_depth_m)
            ctx.pending_depth_m = None
        if depth is not None:
            steps = _attach_depth(steps, depth)
        return steps

    def _clause_body(self, toks: list[Tok], ctx: _Ctx) -> list[Any]:
        words = [t.text for t in toks]
        text = " ".join(words)
        # strip leading fillers and politeness
        while words and (words[0] in lx.SEQUENCE_FILLERS or words[0] in _CLAUSE_OPENERS):
            toks, words = toks[1:], words[1:]
        if not words or all(w in _CLAUSE_OPENERS or w in _PAD_WORDS or w in {"if", "possible", "perhaps", "maybe"}
                            for w in words):
            return []
        reps, toks = _extract_repetition(toks)
        words = [t.text for t in toks]
        opener = words[:2] in (["start", "with"], ["begin", "with"], ["first", "with"])
        if (opener and _verb_class(words[2:]) is None) or (
                len(words) >= 2 and words[-1] == "first" and _verb_class(words[:-1]) is None):
            # "start with the glider: inspect it", "wreck first: circle it once": the object the next orders are
            # about, not an order itself
            topic = _resolve_target(toks[2:] if opener else toks[:-1], ctx, required=True)
            if topic.kind == "landmark" and topic.landmark is not None:
                ctx.last_landmark = ctx.topic = topic.landmark.id
                ctx.prev_verb = None
                return []
        fenced = _off_limits(words)
        if fenced is not None:
            # "the warship is off limits", "reef-east is a no-go zone": the object named is to be avoided
            toks = [Tok("avoid"), *toks[:fenced]]
            words = [t.text for t in toks]
        if not words:
            if ctx.prev_steps:
                return list(ctx.prev_steps) * (reps - 1) if reps > 1 else list(ctx.prev_steps)
            raise _Clarify(f"What should be repeated in '{text}'?")
        if words[0] in ("repeat", "again") or words[:2] in (["do", "it"], ["do", "that"], ["do", "this"]):
            if not ctx.prev_steps:
                raise _Clarify("There is nothing to repeat yet. What should the vehicle do?")
            count = reps if words[0] == "repeat" and reps > 1 else max(reps, 1)
            if words[0] == "repeat" and reps > 1:
                # "ahead 10 m, snap a photo, repeat three times": everything said so far, three times in all
                done = list(ctx.block_so_far) or list(ctx.prev_steps)
                return done * (count - 1)
            return list(ctx.prev_steps) * count
        self._speed(toks, ctx)
        if _only_a_speed(toks):
            # "..., 1.5 kn", "..., speed 1 m/s", "at 2 knots": the speed of the mission (see _speed), not a step
            return []
        if all(w in _MANNER_WORDS for w in words) and set(words) & (lx.SLOW_WORDS | {"easy"}):
            # ", nice and slow,", "easy does it": a manner of the task, read as its speed
            if "speed_m_s" not in ctx.constraints:
                self._speed([Tok("slowly")], ctx)
            return []
        held = _hold_depth(toks, ctx)
        if held is not None:  # "keep at 20 m" on its own: go to that depth and hold it
            ctx.prev_verb = "dive"
            return [_depth_task(held, ctx.scene.envelope.depth_rating_m)] * reps
        negated = any(w in lx.NEGATIONS for w in words) or (words[0] in {"avoid", "stay", "keep", "remain"} and (
            "away" in words or "clear" in words or "out" in words))
        verb = _verb_class(words)
        limit_clause = words[0] in {"keep", "stay", "remain", "hold", "maintain"} and bool(
            set(words) & {"above", "below", "under", "deeper", "shallower", "beneath", "over", "between", "off", "clear",
                          "least", "most", "altitude", "minimum", "maximum", "max", "min"})
        # a verb-less limit: "max depth 45 m", "minimum altitude 5 m", "depth limit 40 m", "under 2 knots"
        limit_phrase = verb in {None, "depth"} and bool(set(words) & _LIMIT_NOUN_WORDS) and any(t.is_num for t in toks)
        # "avoid the rock and the wreck": a bare object right after an avoided one is avoided too
        avoid_more = verb is None and ctx.prev_verb == "avoid" and any(
            w in lx.OBJECT_NOUNS or w in ctx.scene.ids() for w in words)
        group = _quantified(toks, ctx)
        if group is not None and (negated or verb in {"avoid", "stay"}):
            ctx.no_go.extend(lm.id for lm in group[2])  # "avoid both reefs", "stay clear of all the rocks"
            ctx.prev_verb = "avoid"
            return []
        if negated or verb in {"avoid", "stay"} or limit_clause or limit_phrase or avoid_more:
            n_go = len(ctx.no_go)
            handled = self._constraint_clause([Tok("avoid"), *toks] if avoid_more else toks, ctx,
                                              negated or avoid_more)
            if handled is not None:
                ctx.prev_verb = "avoid" if len(ctx.no_go) > n_go else None
                return handled
        if verb is None and ctx.prev_verb in {"go", "reach", "inspect", "survey", "photo"} and any(
                w in lx.OBJECT_NOUNS or w in ctx.scene.ids() for w in words) and not any(
                w in _UNIT_WORDS for w in words) and not _side(words) and not _next_acts_there(ctx):
            verb = ctx.prev_verb  # "survey reef one, then reef two", "..., then the east reef": the same action
            if verb == "photo":  # "photograph the warship, then the glider": a photo of the glider
                toks = [Tok("photograph"), *toks]
                words = ["photograph", *words]
            elif verb == "survey" and any(isinstance(s, Circle) for s in ctx.prev_steps):
                # "circle reef 1 three times, then reef 2 once": an orbit again (it had been a survey of reef 2)
                toks = [Tok("circle"), *toks]
                words = ["circle", *words]
        bare = verb is None and _noun_phrase_only(toks, ctx)
        if bare:
            steps_np = self._bare_noun_phrase(toks, ctx)
            if steps_np is not None:
                return steps_np
        if verb is None:
            if _side(words) or any(w in lx.COMPASS and w not in lx.AMBIGUOUS_COMPASS for w in words) or any(
                    t.is_num for t in toks):
                odd = [t.text for t in toks if not t.is_num and not t.is_punct and t.text not in _BARE_OK]
                if odd:
                    # "from 12 m away" on its own: a quantity with no task to use it
                    raise _Clarify(f"I did not understand the part '{text}' (what should '{odd[0]}' mean here?). "
                                   + _capabilities())
                if _side(words) and not any(t.is_num and i + 1 < len(toks) and toks[i + 1].text in lx.LENGTH_UNITS
                                            for i, t in enumerate(toks)):
                    verb = "turn"  # "left 90" in a run-on: a turn, whatever came before
                elif any(w in lx.FORWARD_WORDS for w in words) and not _side(words):
                    verb = "go"  # "fwd 5 m" after a turn
                elif _has_length(toks) and set(words) & _VERTICAL_WORDS:
                    # "turn right 25, then down 3 m": a change of depth (it had been read as more of the turn)
                    verb = "rise" if set(words) & _VERTICAL_WORDS - _DOWN_WORDS - {"deeper", "lower"} else "dive"
                elif _has_length(toks) and ctx.prev_verb == "turn" and not _side(words):
                    verb = "go"  # "steady on 270, then 40 m": a length after a turn is the run on the new course
                else:
                    verb = ctx.prev_verb or ("turn" if _side(words) else "go")
            elif any(w in lx.CANYON_NOUNS for w in words):
                verb = "go"
            elif _has_home(words) and (words[0] in {"back", "home", "to", "straight"} or "back" in words):
                verb = "return"  # "..., then back to base"
            elif any(w in lx.OFFTOPIC_WORDS for w in words):
                raise _Refuse(f"'{text}' is off-topic: I only pilot the underwater vehicle. " + _capabilities(),
                              "out of domain")
            elif ctx.prev_verb in {"go", "reach", "inspect", "survey", "photo"} and any(
                    w in lx.OBJECT_NOUNS or w in ctx.scene.ids() for w in words):
                verb = ctx.prev_verb
            elif any(w in lx.CAMERA_NOUNS for w in words):
                verb = "photo"
            else:
                if any(w in lx.DOMAIN_HINTS for w in words):
                    raise _Clarify(f"I did not understand '{text}'. " + _capabilities())
                # part of a command about the vehicle, but not understood: ask, do not refuse
                raise _Clarify(f"I did not understand the part '{text}'. " + _capabilities())
        if verb in {"go", "turn"} and {"round", "around"} & set(words) and (
                reps > 1 or set(words) & _ORBIT_WORDS - {"round"} or (verb == "go" and _goes_round_object(words, ctx))
        ) and _side(words) is None and (
                verb == "go" or any(w in lx.OBJECT_NOUNS or w in ctx.scene.ids() for w in words)):
            # "go round the rock twice", "swing round the buoy 3 times": an orbit, counted (not U-turns)
            verb = "survey"
        handler = getattr(self, f"_v_{verb}")
        steps: list[Any]
        if group is not None:
            # "survey both reefs", "inspect all the wrecks": the action once per landmark, in the scene's order
            k, end, cands = group
            steps = []
            for lm in cands:
                one = [*toks[:k], Tok(lm.id), *toks[end + 1:]]
                steps.extend(handler(one, [t.text for t in one], ctx))
        else:
            steps = handler(toks, words, ctx)
        ctx.prev_verb = verb
        ctx.prev_steps = list(steps)
        out = list(steps) * reps
        if reps > 1:
            ctx.notes.append(f"'{text}': repeated {reps} times")
        return out

    def _bare_noun_phrase(self, toks: list[Tok], ctx: _Ctx) -> list[Any] | None:
        """A clause that only names a landmark. Before an order about 'it' ("the navy ship, circle it") it is
        that order's topic; before an order with no object ("then the glider, take a picture") or as an item of
        a list with no verb yet ("first the buoy, then the rock, ..."), a visit there."""
        target = _resolve_target(toks, ctx, required=False)
        if target.kind != "landmark" or target.landmark is None:
            return None
        lm = target.landmark
        if set(ctx.next_words) & {"it", "there", "them", "that", "this"}:
            ctx.last_landmark = ctx.topic = lm.id
            ctx.prev_verb = None
            ctx.prev_steps = []
            return []
        if ctx.prev_verb is None or _next_acts_there(ctx):
            steps = self._goto_landmark(lm, ctx)
            ctx.prev_verb = "go"
            ctx.prev_steps = list(steps)
            return steps
        return None

    # -- speed and constraints ------------------------------------------------------------------
    def _speed(self, toks: list[Tok], ctx: _Ctx) -> None:
        env = ctx.scene.envelope
        words = [t.text for t in toks]
        speed: float | None = None
        for i, t in enumerate(toks):
            if t.is_num and i + 1 < len(toks) and toks[i + 1].text in lx.SPEED_UNITS:
                speed = float(t.num or 0.0) * lx.SPEED_UNITS[toks[i + 1].text]
                ctx.used.add(id(t))
        if speed is None and "speed_m_s" in ctx.constraints and all(w in _MANNER_WORDS for w in words):
            return  # "0.5 m/s max, nice and slow": the said speed stands
        if speed is None:
            if any(w in lx.SLOW_WORDS for w in words):
                speed = round(0.5 * env.cruise_speed_m_s, 3)
                ctx.notes.append(f"'slowly' taken as {speed:g} m/s")
            elif ("speed" in words and any(w in lx.FAST_WORDS for w in words)) or "quickly" in words:
                speed = env.max_speed_m_s
            elif "cruise" in words and "speed" in words:
                speed = env.cruise_speed_m_s
        if speed is not None:
            if speed <= 0.0 or speed > env.max_speed_m_s:
                raise _Refuse(f"a speed of {speed:.2f} m/s is outside the vehicle's envelope "
                              f"(0, {env.max_speed_m_s:g}] m/s")
            ctx.constraints["speed_m_s"] = round(speed, 3)

    def _constraint_clause(self, toks: list[Tok], ctx: _Ctx, negated: bool) -> list[Any] | None:
        words = [t.text for t in toks]
        env = ctx.scene.envelope
        nums = [i for i, t in enumerate(toks) if t.is_num]
        if nums and all(i + 1 < len(toks) and toks[i + 1].text in lx.SPEED_UNITS for i in nums) and (_verb_class(
                words) in {None, "stay"} or words[0] in _LIMIT_OPENERS):  # "keeping under 1 knot": no step forward
            return []  # "under 2 knots", "keeping to 1 m/s": the speed is already a constraint (see _speed)
        qty = _length(toks)
        if any(w in {"seabed", "seafloor", "bottom", "floor", "altitude", "ground"} for w in words) and qty:
            _length(toks, ctx.used)
            ctx.constraints["min_altitude_m"] = qty
            return []
        deeper_than = ("deeper" in words or "below" in words or "beyond" in words
                       or bool({"exceed", "exceeding", "exceeds", "limit", "ceiling", "more", "greater"} & set(words))
                       or "max" in words or "maximum" in words or "most" in words)
        shallower_than = "shallower" in words or "above" in words or (negated and bool({"less", "fewer"} & set(words)))
        if qty is not None and ("depth" in words or deeper_than or shallower_than):
            _length(toks, ctx.used)
            if (negated and deeper_than and not {"less", "fewer"} & set(words)) or (
                    not negated and shallower_than) or bool(
                    {"max", "maximum", "limit", "ceiling", "most"} & set(words)):
                ctx.constraints["max_depth_m"] = min(qty, env.depth_rating_m)
                if qty > env.depth_rating_m:
                    ctx.notes.append(f"depth limit {qty:g} m capped at the {env.depth_rating_m:g} m rating")
            else:
                if qty > env.depth_rating_m:
                    raise _Refuse(f"staying below {qty:g} m is outside the depth rating of {env.depth_rating_m:g} m")
                ctx.constraints["min_depth_m"] = qty
            return []
        if negated or words[0] in {"avoid", "stay", "keep", "remain"}:
            target = _resolve_target(toks, ctx, required=False, avoiding=True)
            if target.kind == "landmark" and target.landmark is not None:
                ctx.no_go.append(target.landmark.id)
                return []
            if target.kind == "canyon" and target.region is not None:
                ctx.no_go.append(target.region.id)
                return []
            if any(w in lx.OBSTACLE_NOUNS for w in words):
                ctx.notes.append("obstacle avoidance is always on (check action)")
                return []
            if negated:
                ctx.notes.append(f"ignored negated clause '{' '.join(words)}'")
                return []
        return None

    # -- verb handlers --------------------------------------------------------------------------
    def _v_turn(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        side = _side(words)
        angle = _angle(toks, ctx.used)
        if "quarter" in words:
            angle = 90.0
        if "half" in words or (0.5 in [t.num for t in toks] and "turn" in words and angle == 0.5):
            angle = 180.0
        if any(w in {"full", "complete", "circle", "360"} for w in words) and angle is None:
            angle = 360.0
        heading = _compass(toks, words, allow_letters=True, used=ctx.used)
        if heading is not None and side is None:
            return [_Heading(heading[0], heading[1])]
        onto = _heading_onto(toks)
        if side is not None and onto is not None:
            # "come left to heading 270", "turn right onto 045": the turn goes that way until the heading
            ctx.used.add(id(toks[onto]))
            return [_Heading(float(toks[onto].num or 0.0) % 360.0, f"heading {toks[onto].text}", side)]
        target = _resolve_target(toks, ctx, required=False) if ("to" in words or "towards" in words
                                                                  or "toward" in words or "face" in words) else None
        if side is None and target is not None and target.kind in {"landmark", "canyon"}:
            pos = _target_position(target)
            if pos is not None:
                b = _bearing_deg(ctx.scene.position_ned_m, pos)
                return [_Heading(b, target.landmark.id if target.landmark else "canyon")]
        if side is None:
            if "around" in words or "round" in words or "about" in words or "uturn" in words or "back" in words or angle == 180.0:
                return [TurnRight(angle_deg=180.0)]
            if angle is not None:
                raise _Clarify(f"Turn {angle:g} degrees to the left (port) or to the right (starboard)?")
            raise _Clarify("Which way should the vehicle turn: left (port) or right (starboard), and by how much?")
        turn = TurnLeft if side == "left" else TurnRight
        if angle is not None and not (0.0 < angle <= 360.0):
            raise _Refuse(f"a turn of {angle:g} degrees is outside the allowed range (0, 360] degrees")
        one = turn(angle_deg=round(angle if angle is not None else 90.0, 3))
        if "opposite" in words:
            return [one, one]
        if "around" in words:
            return [one] * 4
        return [one]

    def _v_go(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        env = ctx.scene.envelope
        course = _course_number(toks)
        if course is not None:
            # "steer 045", "come to 270 and go 30 m": a helm order to a course, and a distance if one is said
            k, value = course
            ctx.used.add(id(toks[k]))
            rest = [*toks[:k], *toks[k + 1:]]
            dist = _length(rest, ctx.used) if any(t.is_num for t in rest) else None
            steps: list[Any] = [_Heading(value, f"heading {toks[k].text}")]
            return [*steps, MoveForward(distance_m=dist)] if dist is not None else steps
        if "back" in words and ctx.prev_steps and isinstance(ctx.prev_steps[-1], TurnLeft | TurnRight) \
                and ctx.prev_steps[-1].angle_deg == 180.0 and not _has_home(words):
            # "turn around and head back 40 m": after a U-turn, back is forward
            toks = [t for t in toks if t.text != "back"]
            words = [t.text for t in toks]
        if any(w in lx.BACKWARD_WORDS for w in words) or ("back" in words and _length(toks) is not None
                                                          and not _has_home(words)):
            raise _Refuse("the vehicle cannot move backwards (it has no reverse thrust for manoeuvring); "
                          "ask it to turn around and move forward instead")
        if "up" in words and not any(w in lx.CANYON_NOUNS for w in words) and ("surface" in words
                                                                             or _length(toks) is not None):
            return self._v_rise(toks, words, ctx)
        if ("down" in words or "deeper" in words) and not any(w in lx.CANYON_NOUNS for w in words) and _length(
                toks) is not None:
            return self._v_dive(toks, words, ctx)
        if "depth" in words:
            return self._v_dive(toks, words, ctx)
        if "surface" in words:
            return [Surface()]
        if "back" in words and not _has_home(words) and {"there", "here", "that"} & set(words):
            # "go back over there": back to a place named before, or a question
            target = _resolve_target(toks, ctx, required=True)
            if target.kind == "landmark" and target.landmark is not None:
                return self._goto_landmark(target.landmark, ctx)
        if "back" in words and (_has_home(words) or len([w for w in words if w not in lx.COMMON_WORDS]) <= 1):
            target = _resolve_target(toks, ctx, required=False)
            if target.kind == "landmark" and target.landmark is not None:
                return self._goto_landmark(target.landmark, ctx)
            return [ReturnHome()]
        if ctx.prev_steps and any(w == "within" and k + 2 < len(toks) and toks[k + 1].is_num
                                  and words[k + 2] in lx.LENGTH_UNITS for k, w in enumerate(words)):
            # "..., approach to within 2 m": a standoff from the object, which no task takes; the number stays
            # unused, so the answer asks about it (see _check_all_used), instead of a 2 m step forward
            return []
        target = _resolve_target(toks, ctx, required=False)
        dist = _length(toks)
        if target.kind == "impossible":
            raise _Refuse(f"the vehicle is an underwater vehicle; it cannot go to the {target.word}")
        if target.kind == "deep":
            raise _Refuse(f"the {target.word} lies at about {target.depth_m:g} m, beyond the vehicle's depth rating "
                          f"of {env.depth_rating_m:g} m")
        if target.kind == "home":
            return [ReturnHome()]
        if target.kind == "canyon" and target.region is not None:
            region = target.region
            if target.part == "entry" or (("into" in words or "enter" in words) and target.part is None and not (
                    set(words) & _PREPS_THROUGH)):
                if region.entry_ned_m is None:
                    raise _Clarify(f"The entry of '{region.id}' is not known. Where should the vehicle go?")
                return [GoToPosition(position_ned_m=[round(float(x), 3) for x in region.entry_ned_m])]
            return [TransitCanyon(region_id=region.id)]
        if target.kind == "landmark" and target.landmark is not None:
            if "around" in words and _side(words) is None:
                return [SurveyArea(target_id=target.landmark.id)]
            return self._goto_landmark(target.landmark, ctx)
        if target.kind == "area":
            return [SurveyArea()]
        if target.kind == "none" and set(words) & {"there", "it", "that", "this", "here", "yonder"}:
            there = _resolve_target(toks, ctx, required=True)
            if there.kind == "landmark" and there.landmark is not None:
                # "the soft coral one, go there", "go over there and photograph the rock"; "go to the rock,
                # then go there" is one journey (it had added a step forward)
                last = ctx.block_so_far[-1] if ctx.block_so_far else None
                if isinstance(last, GoToLandmark) and last.landmark_id == there.landmark.id:
                    return []
                return self._goto_landmark(there.landmark, ctx)
        if target.kind == "none" and dist is not None and not (set(words) & (lx.FORWARD_WORDS | set(lx.COMPASS))) \
                and _side(words) is None and any(
                    t.is_num and k + 1 < len(toks) and words[k + 1] in lx.LENGTH_UNITS
                    and (words[k - 1:k] == ["to"] or words[k + 2:k + 3] in (["deep"], ["depth"]))
                    for k, t in enumerate(toks)):
            # to a depth, with no place or way to go: "take us to 15 m", "go to 20 metres" (a length after
            # 'to'), "go 20 m deep", "get 30 m depth" (said by its direction; not a step of 20 m forward)
            return self._v_dive(toks, words, ctx)
        heading = _compass(toks, words, allow_letters=words[0] in {"head", "go", "steer"} or "due" in words,
                           used=ctx.used)
        if dist is not None:
            _length(toks, ctx.used)
        if dist is not None and dist > env.max_range_m:
            raise _Refuse(f"{dist:g} m is beyond the vehicle's range of about {env.max_range_m / 1000:.0f} km "
                          f"({env.endurance_h:g} h at {env.cruise_speed_m_s:g} m/s)")
        if dist is not None and dist <= 0.0:
            raise _Refuse(f"a distance of {dist:g} m does not move the vehicle; give a positive distance")
        if dist is None and heading is None and set(words) & _TRAVERSE:
            # "transit the plateau": a feature to fly through or across that the scene does not know. A
            # bare step forward would be a silent guess (and "done" after 40 m): ask instead.
            unknown = [w for w in words if w.isalpha() and w not in _TRAVERSE_KNOWN]
            if unknown:
                routes = [r.id for r in ctx.scene.canyons()]
                hint = (f" This scene's route is '{routes[0]}': say e.g. 'navigate through the canyon'." if len(routes) == 1
                        else f" Its routes are {', '.join(routes)}." if routes else "")
                raise _Clarify(f"I do not know a '{unknown[0]}' to fly through or across in this scene.{hint} "
                               + _capabilities())
        if dist is None and heading is None and target.kind == "none" and (
                {"where", "wherever"} | lx.INDEFINITE_PLACES) & set(words):
            raise _Clarify(f"Where is that, in '{' '.join(words)}'? Name a place: {_object_list(ctx.scene)}.")
        if dist is None and heading is None and target.kind == "none":
            # "go to the lighthouse": a place the scene does not know is asked about, not flown as a bare step
            for k, w in enumerate(words[:-1]):
                if w not in {"to", "towards", "toward"} and not (w == "for" and k > 0 and (
                        lx.VERBS.get(words[k - 1]) == "go" or words[k - 1] in {"make", "aim", "steer"})):
                    continue  # "head for the Kalpeni bank", "make for X": a destination too
                noun = next((x for x in words[k + 1:k + 4] if x.isalpha() and x not in {"the", "a", "an", "that"}), "")
                if noun and noun not in self._known and noun not in _scene_words(ctx.scene):
                    raise _Clarify(f"I do not know a '{noun}' in this scene. Known objects: "
                                   f"{_object_list(ctx.scene)}. Where should the vehicle go?")
        if dist is None and heading is None and target.kind == "none" and set(words) & _VAGUE_AMOUNTS and not (
                set(words) & lx.FORWARD_WORDS):
            # "move a little": neither how far nor which way is said, a question; "move forward a bit" is one
            # default step forward (the shipped set's reading)
            raise _Clarify("How far should the vehicle go? Give a distance, e.g. 'go forward 20 m'.")
        move = MoveForward(distance_m=dist)
        if heading is not None and dist is None and any(
                w in {"to", "onto"} and words[k + 1:k + 2] in (["heading"], ["course"], ["bearing"])
                for k, w in enumerate(words)):
            return [_Heading(heading[0], heading[1])]  # "go to heading 180": a turn onto it, as 'come to heading'
        if heading is not None:
            return [_Heading(heading[0], heading[1]), move]
        return _modified([move], words)

    def _goto_landmark(self, lm: Landmark, ctx: _Ctx) -> list[Any]:
        ctx.last_landmark = lm.id
        return [GoToLandmark(landmark_id=lm.id)]

    def _v_reach(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        steps = self._v_go(toks, words, ctx)
        if words[0] in _REACH_ONLY and steps == [MoveForward()]:
            # "approach the submarine", "find the lighthouse": a place to reach, not a bare step forward
            named = _named_object(words)
            raise _Clarify((f"There is no {named} in this scene. " if named else "")
                           + f"Where should the vehicle go? Known objects: {_object_list(ctx.scene)}")
        return steps

    def _v_fly(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        if words[0] == "fly" or ("fly" in words and not ({"teleport", "walk", "jump"} & set(words))):
            target = _resolve_target(toks, ctx, required=False)
            if target.kind in {"impossible", "none", "deep"} and not any(w in lx.CANYON_NOUNS for w in words):
                raise _Refuse("the vehicle is an underwater vehicle: it cannot fly"
                              + (f" to the {target.word}" if target.word else ""))
            return self._v_go(toks, words, ctx)
        verb = next(w for w in words if w in lx.IMPOSSIBLE_VERBS)
        raise _Refuse(f"the vehicle cannot {verb}; it can move forward, turn, change depth, look, check and "
                      "take photos")

    def _v_dive(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        env = ctx.scene.envelope
        target = _resolve_target(toks, ctx, required=False)
        if target.kind == "impossible":
            raise _Refuse(f"the vehicle is an underwater vehicle; it cannot go to the {target.word}")
        if target.kind == "deep":
            raise _Refuse(f"the {target.word} lies at about {target.depth_m:g} m, beyond the vehicle's depth rating "
                          f"of {env.depth_rating_m:g} m")
        d = _length(toks)
        if d is not None and target.kind == "landmark" and target.landmark is not None and any(
                w == "at" and k + 1 < len(toks) and toks[k + 1].is_num for k, w in enumerate(words)):
            # "dive to the wreck at 35 m": a journey to the wreck, held at that depth (not a bare change of depth)
            _length(toks, ctx.used)
            return [GoToLandmark(landmark_id=target.landmark.id, depth_m=_checked_depth(d, env.depth_rating_m))]
        d = _length(toks, ctx.used)
        if d is None:
            if target.kind == "landmark" and target.landmark is not None:
                return [ChangeDepth(depth_m=round(float(target.landmark.position_ned_m[2]), 3))]
            raise _Clarify(f"To what depth should the vehicle go? Its depth rating is {env.depth_rating_m:g} m.")
        relative = any(w in {"by", "deeper", "more", "further", "another", "extra", "additional"} for w in words) \
            and "to" not in words
        # "descend 10 m" is 10 m deeper than now; "descend to 10 m" is the absolute depth 10 m
        if not relative and not ({"to", "at", "of", "depth", "until", "till", "reach", "hit"} & set(words)) and (
                _verb_class(words) in {"dive", "rise"} or {"down", "up"} & set(words)):
            relative = True
        sign = -1.0 if _verb_class(words) == "rise" or "up" in words or "shallower" in words else 1.0
        if relative:
            return [_RelDepth(sign * d)]
        return [_depth_task(d, env.depth_rating_m)]

    def _v_rise(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        target = _resolve_target(toks, ctx, required=False)
        if target.kind == "impossible":
            raise _Refuse(f"the vehicle is an underwater vehicle; it cannot climb the {target.word}")
        if "surface" in words or "top" in words:
            return [Surface()]
        if _length(toks) is None:
            raise _Clarify("To what depth should the vehicle rise? Say 'surface' to go to the surface.")
        return self._v_dive(toks, words, ctx)

    def _v_surface(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        if _has_home(words) and not any(w in lx.CANYON_NOUNS for w in words) and not (
                ctx.prev_steps and isinstance(ctx.prev_steps[-1], ReturnHome)):
            return [ReturnHome(), Surface()]  # "surface at home": the way home first (it had been dropped)
        return [Surface()]

    def _v_depth(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        return self._v_dive(toks, words, ctx)

    def _v_look(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        target = _resolve_target(toks, ctx, required=False)
        if target.kind == "landmark" and target.landmark is not None and not (
                "around" in words and _side(words)):
            return self._inspect(target.landmark, ctx)
        if words[0] == "scan" and target.kind == "area":
            return [SurveyArea.model_validate(_survey_dims(toks, ctx.used))]
        base: list[Any] = [Perception()]
        if "around" in words and _side(words) is None:
            return base
        return _modified(base, words)

    def _v_check(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        if not any(w in lx.OBSTACLE_NOUNS for w in words):
            target = _resolve_target(toks, ctx, required=False)
            if target.kind == "landmark" and target.landmark is not None:
                return self._inspect(target.landmark, ctx)
        return _modified([Check()], words)

    def _inspect(self, lm: Landmark, ctx: _Ctx) -> list[Any]:
        ctx.last_landmark = lm.id
        return [InspectObject(landmark_id=lm.id)]

    def _v_inspect(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        target = _resolve_target(toks, ctx, required=True)
        if target.kind == "landmark" and target.landmark is not None:
            return self._inspect(target.landmark, ctx)
        if target.kind == "canyon" and target.region is not None:
            return [SurveyArea.model_validate({"target_id": target.region.id, **_survey_dims(toks, ctx.used)})]
        named = _named_object(words)
        raise _Clarify((f"There is no {named} in this scene. " if named else "")
                       + "Which object should the vehicle inspect? Known objects: " + _object_list(ctx.scene))

    def _v_photo(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        if not ctx.scene.envelope.has_camera:
            raise _Refuse("the vehicle has no camera")
        count = 1
        for i, t in enumerate(toks):
            if t.is_num and i + 1 < len(toks) and toks[i + 1].text in lx.CAMERA_NOUNS:
                count = int(t.num or 1)
        if count < 1 or count > MAX_TASKS:
            raise _Refuse(f"{count} photos is outside the allowed range [1, {MAX_TASKS}]")
        shots: list[Any] = [TakePhoto()] * count
        # the verb need not open the clause: "go photograph the vent", "maybe we photograph the pinnacle"
        if any(w in {"of", "at"} for w in words) or words[0] in {"photograph", "photo", "picture", "image"} or (
                "photograph" in words):
            target = _resolve_target(toks, ctx, required=False)
            if target.kind == "landmark" and target.landmark is not None:
                if ctx.last_landmark == target.landmark.id and ctx.prev_steps:
                    return shots
                return [*self._goto_landmark(target.landmark, ctx), *shots]
            if target.kind == "canyon" and target.region is not None and target.part == "exit":
                if ctx.prev_steps and isinstance(ctx.prev_steps[-1], TransitCanyon):
                    return shots  # "cross the plateau, take a picture at the far end": there already
                return [TransitCanyon(region_id=target.region.id), *shots]
            named = _named_object(words[words.index("of") + 1:] if "of" in words else words[1:])
            if target.kind == "none" and named is not None and named not in lx.CAMERA_NOUNS:
                # "photograph the submarine": not a photo of whatever is ahead
                raise _Clarify(f"There is no {named} in this scene. Known objects: {_object_list(ctx.scene)}. "
                               "What should the vehicle photograph?")
        return _modified(shots, words)

    def _v_survey(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        orbit = next((w for w in words if w in _ORBIT_WORDS), None)
        if orbit is None and lx.VERBS.get(words[0]) in {"go", "turn"} and {"round", "around"} & set(words):
            orbit = "round"
        # an orbit of 'it' wherever the orbit word is ("make 3 circles around it" had surveyed an area)
        target = _resolve_target(toks, ctx, required=orbit is not None and (
            words[0] in {"circle", "orbit", "encircle"} or orbit in _LAP_NOUNS | _LAP_SINGULARS | {"round"})
                                 and any(w in lx.PRONOUNS for w in words))
        dims = _survey_dims(toks)
        if orbit is None or target.kind != "landmark":
            dims = _survey_dims(toks, ctx.used)
        if orbit is not None and target.kind == "landmark" and target.landmark is not None:
            ctx.last_landmark = target.landmark.id
            return [Circle(landmark_id=target.landmark.id)]
        if orbit is not None and target.kind not in {"canyon"} and words[0] in {"circle", "orbit", "encircle"}:
            named = _named_object(words)
            raise _Clarify((f"There is no {named} in this scene. " if named else "")
                           + f"Which object should the vehicle circle? Known objects: {_object_list(ctx.scene)}")
        if target.kind == "landmark" and target.landmark is not None:
            ctx.last_landmark = target.landmark.id
            return [SurveyArea.model_validate({"target_id": target.landmark.id, **dims})]
        if target.kind == "canyon" and target.region is not None:
            return [SurveyArea.model_validate({"target_id": target.region.id, **dims})]
        if target.kind in {"impossible", "deep"}:
            raise _Refuse(f"the vehicle cannot survey the {target.word}")
        named = _named_object(words) if target.kind == "none" else None
        if named is not None and named not in _SURVEYABLE and named not in lx.COMMON_WORDS and named not in lx.VERBS:
            # "survey the submarine": a thing the scene does not have, not an area around wherever the vehicle is
            raise _Clarify(f"There is no {named} in this scene. Known objects: {_object_list(ctx.scene)}. "
                           "What should the vehicle survey?")
        return [SurveyArea.model_validate(dims)]

    def _v_return(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        if "surface" in words:
            return [Surface()]
        target = _resolve_target(toks, ctx, required=False)
        if target.kind == "landmark" and target.landmark is not None:
            return self._goto_landmark(target.landmark, ctx)
        return [ReturnHome()]

    def _v_avoid(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        raise _Clarify(f"What should the vehicle avoid in '{' '.join(words)}'? Known objects: "
                       + _object_list(ctx.scene))

    def _v_stay(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        if set(words) & _STANDOFF_WORDS and not set(words) & {"depth", "deep"}:
            # "staying 8 m from it", "keep 20 m away": a standoff distance no task takes; the number stays
            # unused, so the answer asks about that part (see _check_all_used)
            return []
        d = _length(toks, ctx.used)
        if d is not None:
            return [_depth_task(d, ctx.scene.envelope.depth_rating_m)]
        raise _Clarify(f"I did not understand '{' '.join(words)}'. " + _capabilities())

    def _v_stop(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        """'stop at the exit' ends a transit there; 'stop' / 'stop there' after a task adds nothing."""
        target = _resolve_target(toks, ctx, required=False)
        if target.kind in {"canyon", "landmark", "home", "surface"}:
            steps = self._v_go(toks, words, ctx)
            if ctx.prev_steps and steps and ctx.prev_steps[-1] == steps[-1]:
                return []
            return steps
        if ctx.prev_steps:
            return []
        raise _Clarify("Stop where? The vehicle can hold no position on its own; tell it where to go, or say "
                       "'surface'. " + _capabilities())

    def _v_repeat(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        return list(ctx.prev_steps)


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


def _drop_fillers(toks: list[Tok]) -> list[Tok]:
    """Drop padding ("umm", "thanks a lot", "could you maybe ... for me") wherever it is."""
    toks = _drop_thanks(_drop_radio(toks))
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        for phrase in _FILLER_BY_FIRST.get(toks[i].text, ()):
            n = len(phrase)
            if tuple(t.text for t in toks[i:i + n]) == phrase and all(t.num is None for t in toks[i:i + n]):
                i += n
                break
        else:
            t = toks[i]
            if t.num is None and t.text in lx.FILLER_WORDS:
                i += 1
                continue
            out.append(t)
            i += 1
    # radio procedure at the end of a message: "..., over", "..., over and out", "..., out"
    while len(out) >= 2:
        tail = next((n for n in (3, 2, 1) if len(out) > n and tuple(t.text for t in out[-n:]) in _PROWORD_TAILS
                     and out[-n - 1].is_punct), 0)
        if tail:
            out = out[:-tail - 1]
        elif out[-1].is_punct and len(out) > 2 and out[-2].text in {"over", "out"} and out[-3].is_punct:
            out = out[:-3]
        else:
            break
    out = _drop_call_sign(out)
    while out and out[0].is_punct:  # "erm, right, ...": the comma the dropped "erm" leaves
        out = out[1:]
    # "right then, ...", "right, ...": an interjection, not a turn
    if len(out) >= 2 and out[0].text == "right" and out[1].text in {"then", "so", ",", "ok", "okay"}:
        out = out[2:] if len(out) > 2 and out[1].text in {"then", "so"} and out[2].is_punct else out[1:]
        if out and out[0].text in {"then", "so"}:
            out = out[1:]
    return _drop_discourse(_drop_label(out))


# a story told before the order ("the divers lost a camera near the rock yesterday, the boss is not happy, long
# story short, photograph the rock"): statements, said with a finite verb, that carry no number and no limit
_STATEMENT_VERBS = frozenset({"is", "are", "was", "were", "am", "be", "been", "has", "have", "had", "it's", "there's",
                              "that's", "he's", "she's", "would", "could", "can", "will", "got", "lost", "ran",
                              "went", "said", "says", "told", "think", "thinks", "thought", "want", "wants", "need", "needs", "love", "asked", "reckon", "hope", "seems", "looks"})
_STORY_BLOCKERS = frozenset({"avoid", "above", "below", "deeper", "shallower", "under", "limit", "limits", "depth", "speed", "slow", "slowly", "fast", "without", "usual",
                             "yourself"})
_STORY_REFS = frozenset({"it", "its", "them", "that", "there"})
_ORDER_LEAD = frozenset({"so", "and", "but", "then", "now", "just", "ok", "okay", "anyway", "anyways", "right",
                         "fine", "alright", "well", "first", "firstly"})
_STORY_PIVOTS = ((("long", "story", "short"), 3), (("to", "cut", "a", "long", "story", "short"), 6),
                 (("nothing", "fancy"), 2), (("fingers", "crossed"), 2), (("but", "fine"), 2))


def _order_start(seg: Sequence[Tok]) -> int | None:
    """Where the order in a segment starts: its first word a verb (after 'so', 'just', 'anyway' ...), or a verb
    after 'to' ('I need you to go ...', 'what we need is for the vehicle to go ...'); None in a statement."""
    words = [t.text for t in seg]
    k = 0
    while k < len(words) and words[k] in _ORDER_LEAD:
        k += 1
    if k < len(words) and words[k] in lx.VERBS and words[k] not in _STATEMENT_VERBS:
        return k
    if k + 1 < len(words) and words[k] in {"a", "an", "some"} and (words[k + 1] in lx.VERBS
                                                                    or words[k + 1] in lx.CAMERA_NOUNS):
        return k  # "first a survey of the pipeline, then photos of the wreck"
    for i in range(k + 1, len(words)):
        if words[i] not in lx.VERBS or words[i] in _STATEMENT_VERBS:
            continue
        if words[i - 1] in {"you", "we", "then", "and", "so"} or (
                words[i - 1] == "to" and i >= 2 and words[i - 2] not in lx.VERBS):
            return i  # "can you swing by ...", "I need you to go ...", "for the vehicle to go ..."
    return None


def _story_blocked(seg: Sequence[Tok]) -> bool:
    """A part of a story that must not be dropped: a quantity ('at 30 m', 'twice' stays, '3 times' not), a limit
    ('above', 'avoid', 'slowly'), or a negated order ('don't go below ...'; 'we don't have long' is a statement)."""
    if seg and seg[0].text in _CONDITION_OPENERS:
        return True  # "if the path ahead is free, move forward": a condition of the order
    for i, t in enumerate(seg):
        nxt = seg[i + 1].text if i + 1 < len(seg) else ""
        if t.is_num and (nxt in _UNIT_WORDS or nxt in {"times", "x", "laps", "percent"}):
            return True
        if t.text in _STORY_BLOCKERS:
            return True
        if t.text in {"clear", "away", "off"} and (nxt in {"of", "from"} or (i > 0 and seg[i - 1].text in _LIMIT_OPENERS)):
            return True  # "keep clear of the wreck", "stay off the reef"
        if t.text in lx.NEGATIONS and nxt in lx.VERBS and nxt not in _STATEMENT_VERBS:
            return True
        if t.text == "to" and nxt and nxt not in _TO_OBJECTS and not seg[i + 1].is_num:
            return True  # "gonna need ya to hit the canyon": a request said as a statement, never story
    return False


_CONDITION_OPENERS = frozenset({"if", "when", "whenever", "unless", "once", "while", "until", "till", "after",
                                "before", "in", "provided", "assuming", "should"})
_TO_OBJECTS = frozenset({"the", "a", "an", "this", "that", "these", "those", "my", "our", "your", "his", "her",
                         "their", "its", "me", "us", "him", "them", "it", "some", "be"})


def _drop_backstory(toks: list[Tok], scene_words: frozenset[str] = frozenset()) -> list[Tok]:
    """The story before the order goes: the segments (between punctuation, or up to 'long story short', 'but
    fine', 'nothing fancy') before the first one that gives an order, when they are statements (a finite verb:
    'the boss is not happy', 'we rebooted twice') with no number, no limit ('stay above ...', 'avoid ...') and
    nothing the order refers back to ('it', 'again'). What is left is the order, read as usual."""
    segs: list[list[Tok]] = []
    cur: list[Tok] = []
    for t in toks:
        if t.is_punct:
            if cur:
                segs.append(cur)
            segs.append([t])
            cur = []
        else:
            cur.append(t)
    if cur:
        segs.append(cur)
    dropped = 0
    statement = False
    for seg in segs:
        if seg[0].is_punct:
            dropped += 1
            continue
        words = [t.text for t in seg]
        start = _order_start(seg)
        pivot = next((i + n for i in range(len(words)) for p, n in _STORY_PIVOTS if tuple(words[i:i + n]) == p), None)
        if pivot is not None and (start is None or start >= pivot):
            if _story_blocked(seg[:pivot]):
                return toks
            statement = True
            rest = seg[pivot:]
            start_rest = _order_start(rest)
            if start_rest is None:
                dropped += len(seg)
                continue
            dropped += pivot + start_rest
            break
        if start is not None:
            if start > 1 and words[start - 1] in {"to", "so"} and any(w in _STATEMENT_VERBS for w in words[:start]) \
                    and not _story_blocked(seg[:start]) and not any(w in lx.VERBS for w in words[:start - 1]):
                dropped += start  # "what we need today is for the vehicle to | go to the buoy"
                statement = True
            break
        if _story_blocked(seg):
            return toks
        statement = statement or any(w in _STATEMENT_VERBS or (len(w) > 4 and w.endswith("ed")) for w in words)
        dropped += len(seg)
    else:
        return toks
    if not statement or dropped == 0:
        return toks
    out = toks[dropped:]
    while out and out[0].is_punct:
        out = out[1:]
    # the order refers back into the story ('the wreck looks odd, inspect it'): keep the story for it
    told = {t.text for t in toks[:dropped]} & scene_words
    for t in out:
        if t.text in scene_words and t.text not in _DESCRIPTION_GLUE:
            break
        if told and t.text in _STORY_REFS and not (t.text == "there" and any(u.text in scene_words for u in out)):
            return toks
    return out if out else toks


_CORRECTION = "scratchthat"  # the tokenizer's mark of a self-correction ("no wait", "I mean", "make that")
_NP_STOP = frozenset(lx.VERBS) | _PREPS_TO | _PREPS_THROUGH | _SEQ_WORDS | {"of", "from", "with", "around", "round"}


def _apply_corrections(toks: list[Tok]) -> list[Tok]:
    """The speaker correcting themselves ('go to the wreck, no wait, the rock'; 'turn left 40, make that 60';
    'survey reef 2 - no, reef 1 - and surface'): what follows the mark replaces what was just said. A whole
    order replaces the order before it; a number the last number; a noun phrase the last noun phrase."""
    while True:
        m = next((i for i, t in enumerate(toks) if t.text == _CORRECTION), None)
        if m is None:
            return toks
        pre = toks[:m]
        while pre and pre[-1].is_punct:
            pre = pre[:-1]
        post = toks[m + 1:]
        while post and (post[0].is_punct or post[0].text == _CORRECTION):
            post = post[1:]
        if not pre:  # "I mean, just go home": nothing said yet to correct
            toks = post
            continue
        n = next((i for i, t in enumerate(post) if t.is_punct or t.text in _SEQ_WORDS or t.text == _CORRECTION),
                 len(post))
        repl, rest = post[:n], post[n:]
        # the clause the correction is about: back to the last break
        b = max((i + 1 for i, t in enumerate(pre) if t.is_punct or t.text in {"then", "and", "after", "before"}),
                default=0)
        clause = pre[b:]
        nums = [i for i, t in enumerate(clause) if t.is_num]
        if not repl:
            toks = pre + rest
        elif _verb_class([t.text for t in repl]) is not None or not clause:
            toks = pre[:b] + repl + rest  # a whole new order: the one before it is taken back
        elif repl[0].is_num and nums and all(t.is_num or t.text in _UNIT_WORDS for t in repl):
            k = nums[-1]
            unit = 1 if k + 1 < len(clause) and clause[k + 1].text in _UNIT_WORDS and len(repl) > 1 else 0
            new = clause[:k] + repl + clause[k + 1 + unit:]
            toks = pre[:b] + new + rest
        else:
            j = len(clause)
            while j > 0 and not clause[j - 1].is_punct and clause[j - 1].text not in _NP_STOP:
                j -= 1
            toks = pre[:b] + clause[:max(j, 1)] + repl + rest


def _drop_call_sign(toks: list[Tok]) -> list[Tok]:
    """A radio call that opens the message: 'Vehicle, this is ops.', 'AUV 2, this is control, ...' (who is
    called and who calls, up to the first stop after 'this is'), not an order."""
    k = next((i for i in range(1, min(len(toks) - 2, 5)) if toks[i - 1].text == "," and toks[i].text == "this"
              and toks[i + 1].text == "is"), 0)
    if not k or any(t.is_punct for t in toks[:k - 1]):
        return toks
    end = next((j for j in range(k + 2, min(len(toks), k + 6)) if toks[j].is_punct), 0)
    if not end or end + 1 >= len(toks) or any(t.text in lx.VERBS for t in toks[k + 2:end]):
        return toks
    return toks[end + 1:]


# radio procedure: the station called (the vehicle, by a name it answers to) and the caller ("ops", "surface
# control"), and the procedure words that only manage the exchange ("roger your last", "how copy", "say again")
_RADIO_CALLEES = frozenset({"oceanchat", "auv", "vehicle", "rov", "sub", "drone", "robot", "ecomapper"})
_RADIO_CALLERS = frozenset({"ops", "operations", "control", "surface", "base", "topside", "bridge", "ship",
                            "mothership", "hq", "command", "station", "tender", "support", "dispatch", "boat", "mission",
                            "the", "dive", "deck", "pilot"})
_RADIO_PROWORDS = frozenset({("roger", "your", "last"), ("roger", "that"), ("roger",), ("copy", "that"), ("copy",),
                             ("wilco",), ("affirmative",), ("say", "again"), ("i", "say", "again"), ("how", "copy"),
                             ("how", "do", "you", "copy"), ("do", "you", "copy"), ("break", "break"), ("break",),
                             ("negative",), ("over",), ("out",), ("over", "and", "out"), ("over", "out"),
                             ("roger", "wilco"), ("copy", "all"), ("standby",), ("stand", "by"),
                             # what is left when the filler words 'roger' / 'copy' have gone
                             ("your", "last"), ("how",), ("all",)})


def _radio_call_len(words: Sequence[str]) -> int:
    """How many words at the start of a segment are a radio call: 'oceanchat', 'oceanchat this is ops',
    'ops to oceanchat', 'oceanchat ops' (a segment of call names only); 0 when none."""
    if not words:
        return 0
    if words[0] in _RADIO_CALLEES:
        n = 1
        if words[1:3] == ["this", "is"] or words[1:2] == ["from"]:
            k = 3 if words[1] == "this" else 2
            m = k
            while m < len(words) and m - k < 3 and words[m] in _RADIO_CALLERS:
                m += 1
            return m if m > k else 0
        if all(w in _RADIO_CALLERS for w in words[1:]) and len(words) <= 4:
            return len(words)
        return n
    k = 0
    while k < len(words) and k < 3 and words[k] in _RADIO_CALLERS and words[k] != "the":
        k += 1
    if k and words[k:k + 1] == ["to"] and k + 1 < len(words) and words[k + 1] in _RADIO_CALLEES:
        return k + 2
    return 0


def _drop_radio(toks: list[Tok]) -> list[Tok]:
    """Radio procedure around the orders: 'OceanChat, this is ops, proceed to ...', 'Control to OceanChat,
    descend ...', 'break break, OceanChat, surface', '..., how copy, over', 'roger your last, now ...'. A call
    (the vehicle's name, with its caller) at the start of a segment, and a segment that is only procedure words
    (or the caller's name right after a call), go; the orders between them stay."""
    if not any(t.text in _RADIO_CALLEES or t.text in {"roger", "wilco", "over", "copy", "break", "negative"}
               for t in toks):
        return toks
    segs: list[tuple[list[Tok], list[Tok]]] = []  # (words, the punctuation after them)
    cur: list[Tok] = []
    for t in toks:
        if t.is_punct:
            if segs and not cur:
                segs[-1][1].append(t)
            else:
                segs.append((cur, [t]))
                cur = []
        else:
            cur.append(t)
    if cur:
        segs.append((cur, []))
    out: list[Tok] = []
    after_call = False
    for k, (seg, punct) in enumerate(segs):
        words = [t.text if t.num is None else "#" for t in seg]
        n = _radio_call_len(words)
        rest = seg[n:]
        rest_words = words[n:]
        caller_only = 0 < len(words) <= 4 and all(w in _RADIO_CALLERS | {"this", "is"} for w in words) and (
            words[:2] == ["this", "is"] or len(words) <= 2)
        if (n and rest_words[:1] == ["this"]) or (not n and after_call and caller_only):
            rest, rest_words = [], []  # "oceanchat, ops." / "oceanchat, this is surface control,"
            n = max(n, 1)
        while True:
            p = next((len(q) for q in sorted(_RADIO_PROWORDS, key=len, reverse=True)
                      if tuple(rest_words[:len(q)]) == q and (len(q) == len(rest_words) or rest_words[len(q)] == "now"
                                                              or q[0] in {"roger", "wilco", "copy"})), 0)
            if not p or (rest_words[:1] == ["negative"] and k + 1 == len(segs)):
                break
            rest, rest_words = rest[p:], rest_words[p:]
            n = max(n, 1)
        after_call = bool(n) and not rest
        if n and not rest:
            continue
        out.extend(rest)
        out.extend(punct)
    return out if any(not t.is_punct for t in out) else toks


def _drop_list_numbers(toks: list[Tok]) -> list[Tok]:
    """A numbered list ('1. dive to 25 m 2. transit the canyon 3. surface'): the item numbers 1, 2, 3 ..., each
    before a '.' or ':' and a word, are breaks between orders (the '1.' had been a 1 m step forward). Only when
    the command opens with '1.', and only the next number in turn: 'go to reef 1. then ...' keeps its reef."""
    if len(toks) < 3 or not (toks[0].is_num and toks[0].num == 1.0 and toks[1].text in {".", ":"}):
        return toks
    out: list[Tok] = []
    want, i = 1.0, 0
    while i < len(toks):
        t = toks[i]
        if t.is_num and t.num == want and i + 2 < len(toks) and toks[i + 1].text in {".", ":"} \
                and not toks[i + 2].is_num and not toks[i + 2].is_punct:
            if out and not out[-1].is_punct:
                out.append(Tok(";"))
            want += 1.0
            i += 2
            continue
        out.append(t)
        i += 1
    return out


# the heading of a mission written as a list ("plan: survey the north reef, ...", "here's the plan: ...",
# "mission 2: ..."): everything before the colon, when it only names the list
_LABEL_NOUNS = frozenset({"plan", "mission", "orders", "order", "task", "tasks", "tasking", "objective", "objectives",
                          "instructions", "instruction", "program", "programme", "itinerary", "route", "schedule",
                          "sequence", "agenda", "brief", "briefing", "pattern", "drill",
                          # a field log's heading: "log: descend to 20 m. ...", "note: ..."
                          "log", "logbook", "entry", "note", "notes", "memo", "dive",
                          # a checklist's heading: "todo: ...", "steps: ...", "arvo job: ..." (afternoon)
                          "todo", "checklist", "list", "steps", "step", "job", "jobs", "arvo", "afternoon",
                          "morning", "evening", "tonight"})
_LABEL_WORDS = _LABEL_NOUNS | frozenset({"the", "here", "is", "our", "your", "my", "new", "next", "today", "todays",
                                         "today's", "ok", "okay", "so", "right", "alright", "mission's", "this",
                                         "for", "dive", "run", "of", "a", "as", "follows", "like", "it", "goes",
                                         # the shape a pattern is named by ("box pattern: ...")
                                         "box", "square", "search", "zigzag", "triangle", "triangular", "star"})


def _drop_label(toks: list[Tok]) -> list[Tok]:
    colon = next((i for i, t in enumerate(toks) if t.text == ":"), 0)
    if colon and colon + 1 < len(toks) and any(t.text in _LABEL_NOUNS for t in toks[:colon]) and all(
            t.text in _LABEL_WORDS or (t.is_num and t.num is not None and t.num < 100) for t in toks[:colon]):
        return toks[colon + 1:]
    return toks


# words that only get the listener's attention or urge them on, at the start of a clause and before a comma:
# "listen, I need you to ...", "go on then, head home", "come on, ..."; "look" only before a clause about
# the speaker ("look, we need ..."), since "look, then turn left" is a look
_DISCOURSE = (("listen",), ("wait",), ("hold", "on"), ("hang", "on"), ("go", "on", "then"), ("go", "on"), ("come", "on"), ("come", "on", "then"),
              ("carry", "on", "then"), ("carry", "on"), ("off", "you", "go"), ("here", "we", "go"), ("let's", "go"), ("lets", "go"))
_LOOK_SPEAKER = frozenset({"i", "we", "you", "just", "can", "could", "would", "the", "so", "ok", "okay", "right"})
# the phrases by their first word, the longest first
_DISCOURSE_BY_FIRST: dict[str, tuple[tuple[str, ...], ...]] = {
    w: tuple(sorted((p for p in _DISCOURSE if p[0] == w), key=len, reverse=True)) for w in {p[0] for p in _DISCOURSE}}


def _drop_discourse(toks: list[Tok]) -> list[Tok]:
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        if (not out or out[-1].is_punct) and toks[i].num is None:
            n = next((len(p) for p in _DISCOURSE_BY_FIRST.get(toks[i].text, ())
                      if tuple(t.text for t in toks[i:i + len(p)]) == p), 0)
            if not n and toks[i].text == "look" and i + 2 < len(toks) and toks[i + 1].text == "," \
                    and toks[i + 2].text in _LOOK_SPEAKER:
                n = 1
            # only before a comma and more words: a bare "go on" or "listen" stays an order
            if n and i + n + 1 < len(toks) and toks[i + n].text in {",", ";", "!", "."} \
                    and not toks[i + n + 1].is_punct and toks[i + n + 1].text not in _SEQ_WORDS:
                i += n + 1
                continue
        out.append(toks[i])
        i += 1
    return out


_THANKS_STOP = lx.DOMAIN_HINTS | lx.HOME_WORDS | frozenset(lx.VERBS) | frozenset(lx.OBJECT_NOUNS) | _SEQ_WORDS
_PROWORD_TAILS = frozenset({("over",), ("out",), ("over", "and", "out"), ("over", "out")})


def _drop_thanks(toks: list[Tok]) -> list[Tok]:
    """'thanks heaps', 'cheers for that', 'thank you so very much': thanks and the words after them up to
    the next punctuation, as long as none of them is about the vehicle (a number, a mission word)."""
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        t = toks[i]
        if t.num is None and t.text in lx.GRATITUDE_WORDS:
            # "many thanks", "a big thank you", "much appreciated": the words in front that strengthen them
            while out and out[-1].num is None and out[-1].text in lx.GRATITUDE_INTENSIFIERS:
                out.pop()
            if out and out[-1].text in {"a", "an"} and (len(out) == 1 or out[-2].is_punct):
                out.pop()
            j = i + 1
            while j < len(toks) and not toks[j].is_punct and toks[j].num is None and toks[j].text not in _THANKS_STOP:
                j += 1
            i = j
            continue
        out.append(t)
        i += 1
    return out


_VAGUE_PHRASES = (("last", "time"), ("same", "as"), ("like", "before"), ("as", "before"), ("what", "to", "do"),
                  ("you", "know", "what"), ("as", "always"), ("like", "always"), ("what", "we"), ("we", "always"),
                  ("we", "usually"), ("we", "normally"),
                  # a place only the speaker's memory holds: "go back to where we were before"
                  ("where", "we", "were"), ("where", "we", "just", "were"), ("where", "you", "were"),
                  ("where", "we", "left", "off"), ("previous", "position"), ("previous", "spot"),
                  ("previous", "location"), ("last", "position"), ("last", "spot"), ("last", "location"),
                  ("same", "place"), ("same", "spot"),
                  # the task left to the vehicle to work out: "just sort it out", "deal with it"
                  ("sort", "it", "out"), ("sort", "it"), ("deal", "with", "it"), ("handle", "it"),
                  ("figure", "it", "out"), ("work", "it", "out"))
# handing over without saying what to do: a question too
_DELEGATION_PHRASES = (("take", "it", "from", "here"), ("up", "to", "you"), ("you", "decide"), ("your", "call"),
                       ("surprise", "me"), ("whatever", "you", "think"), ("do", "your", "thing"),
                       ("you", "have", "control"), ("over", "to", "you"), ("all", "yours"), ("hand", "over"),
                       ("handing", "over"), ("take", "over"), ("take", "the", "helm"), ("take", "the", "wheel"),
                       ("take", "the", "con"), ("take", "the", "conn"), ("as", "you", "see", "fit"),
                       ("leave", "it", "to", "you"), ("on", "your", "own"), ("dealer's", "choice"))
# handing over by its words: "you" with a word of control or choice ("you have the helm", "your choice")
_HANDOVER_YOU = frozenset({"you", "your", "yours"})
_HANDOVER_WORDS = frozenset({"control", "charge", "helm", "con", "conn", "wheel", "call", "choice", "choose",
                             "decide", "discretion", "judgement", "judgment", "pick", "command"})


def _by_first(phrases: Sequence[tuple[str, ...]]) -> dict[str, tuple[tuple[str, ...], ...]]:
    """Phrases indexed by their first word (built once, so a lookup tries only the phrases that can start there)."""
    out: dict[str, tuple[tuple[str, ...], ...]] = {}
    for p in sorted(phrases, key=len, reverse=True):  # the longest first: "if you would be so kind", not "if you would"
        out[p[0]] = (*out.get(p[0], ()), p)
    return out


_FILLER_BY_FIRST = _by_first(lx.FILLER_PHRASES)
_VAGUE_INDEX = _by_first(_VAGUE_PHRASES)
_DELEGATION_INDEX = _by_first(_DELEGATION_PHRASES)


def _has_phrase(words: Sequence[str], index: dict[str, tuple[tuple[str, ...], ...]]) -> bool:
    """Whether ``words`` hold one of the phrases of ``index`` (see :func:`_by_first`)."""
    return any(tuple(words[i:i + len(p)]) == p for i, w in enumerate(words) for p in index.get(w, ()))


def _is_vague(words: Sequence[str]) -> bool:
    """'the usual', 'same as last time', 'you know what to do': a reference to an unspoken mission."""
    if set(words) & lx.VAGUE_WORDS:
        return True
    if set(words) & _HANDOVER_YOU and set(words) & _HANDOVER_WORDS:
        return True
    return _has_phrase(words, _VAGUE_INDEX) or _has_phrase(words, _DELEGATION_INDEX)


def _asks_to_repeat(words: Sequence[str]) -> bool:
    """'do that again', 'repeat', 'same again', 'once more': a repetition of something not said."""
    return bool({"again", "repeat", "encore"} & set(words)) or words[:2] in (["do", "that"], ["do", "it"]) or (
        "once" in words and "more" in words) or words[:2] == ["same", "again"]


def _vague_question(words: Sequence[str]) -> str:
    if not set(words) & lx.VAGUE_WORDS and not _has_phrase(words, _VAGUE_INDEX):
        return ("What should the vehicle do? Say the task, e.g. 'navigate through the canyon' or 'inspect the "
                "wreck'. " + _capabilities())
    w = next((w for w in words if w in lx.VAGUE_WORDS), "that")
    return (f"I keep no record of earlier missions, so I cannot tell what '{w}' means. Say what the vehicle "
            "should do, e.g. 'navigate through the canyon' or 'inspect the wreck'.")


_HARMABLE = frozenset({"seabed", "seafloor", "bottom", "floor", "wall", "walls", "ship", "boat", "vessel", "diver",
                       "divers", "swimmer", "swimmers", "whale", "whales", "fish", "vehicle", "auv", "it", "them",
                       "that", "this", "hull", "cliff", "rocks", "ground", "sub", "submarine", "yourself",
                       "sand", "mud", "silt", "sediment", "seagrass", "kelp",
                       # the shore: 'drive up onto the beach' runs the vehicle aground
                       "beach", "shore", "shoreline", "coast", "sandbank", "sandbar", "shallows"})


def _check_unsafe(toks: Sequence[Tok], scene: SceneSummary) -> None:
    """'ram the warship', 'crash into the pipeline': refused for safety wherever they appear (but 'without
    hitting the reef' is a constraint, not a request)."""
    words = [t.text for t in toks]
    for i, w in enumerate(words):
        if w not in lx.UNSAFE_VERBS:
            continue
        before = set(words[max(0, i - 3):i])
        if before & lx.NEGATIONS or before & {"avoid", "avoiding", "prevent", "careful", "never"}:
            continue
        rest = [x for x in words[i + 1:i + 5] if x not in {"into", "in", "to", "the", "a", "an", "with", "against"}]
        scene_words = _scene_words(scene)
        if not any(x in lx.OBJECT_NOUNS or x in scene_words or x in _HARMABLE or x in lx.CANYON_NOUNS
                   for x in rest[:3]):
            continue  # "hit 20 m depth", "bump up the speed": no object to hit
        what = " ".join(rest[:2]) if rest else "something"
        raise _Refuse(f"'{w}' would make the vehicle collide with {what}; it must keep clear of objects, the "
                      "seabed and other vessels", "unsafe")
    scene_words = _scene_words(scene)
    for i, w in enumerate(words):
        before = set(words[max(0, i - 4):i])
        if before & lx.NEGATIONS or before & {"avoid", "avoiding", "prevent", "careful", "never"}:
            continue
        if w == "aground" or (w == "ground" and i + 1 < len(words) and words[i + 1] in {"it", "her", "the", "yourself"}
                              and (i == 0 or words[i - 1] in _SEQ_WORDS | {","})):
            raise _Refuse("running aground would damage the vehicle; it must keep clear of the seabed and of "
                          "objects", "unsafe")
        if w not in {"into", "onto"} or not any(lx.VERBS.get(x) in {"go", "reach", "dive"} or x == "speed"
                                  for x in words[max(0, i - 5):i]):
            continue
        # "drive into the rock", "run into the pipeline": a travelling verb into a solid thing (not into a canyon,
        # an area, the water or a turn)
        rest = [x for x in words[i + 1:i + 5] if x not in {"the", "a", "an", "that", "this"}]
        if rest and not (set(rest[:2]) & (lx.CANYON_NOUNS | (lx.AREA_NOUNS - _HARMABLE) | {"water", "current", "position",
                                                                             "wind", "view", "range"})) and any(
                (x in lx.OBJECT_NOUNS or x in scene_words or x in _HARMABLE) and x not in lx.PRONOUNS
                for x in rest[:3]):
            raise _Refuse(f"going {w} {' '.join(rest[:2])} would make the vehicle collide with it; it must keep "
                          "clear of objects, the seabed and other vessels", "unsafe")


_HANDLED_OK = lx.CAMERA_NOUNS | lx.LOOK_NOUNS | {"data", "imagery", "readings", "measurements", "footage", "speed",
                                                "pace", "position", "fix"}


def _check_manipulation(toks: Sequence[Tok]) -> None:
    """'pick up the buoy', 'tow the glider home': the vehicle has no manipulator and no tow point, so a
    request to handle an object is impossible, wherever it is ('grab a photo' is a photo)."""
    words = [t.text for t in toks]
    for i, w in enumerate(words):
        if w == "bring":
            # "bring the glider up to the boat": an object carried (the vehicle itself is brought home: 'it', 'her')
            obj = next((x for x in words[i + 1:i + 4] if x not in {"the", "a", "an", "that", "this"}), "")
            if obj in lx.OBJECT_NOUNS and obj not in _HANDLED_OK and set(words[i + 2:i + 7]) & _CARRY_TO:
                raise _Refuse(f"the vehicle cannot carry the {obj}: it has no manipulator arm and no tow point; it "
                              "can look at it, photograph, inspect, circle or survey it")
            continue
        if w not in lx.MANIPULATION_VERBS:
            continue
        rest = [x for x in words[i + 1:i + 4] if x not in {"up", "a", "an", "the", "some", "me", "us", "another"}]
        if rest and rest[0] in _HANDLED_OK:
            continue
        if set(words[max(0, i - 3):i]) & lx.NEGATIONS:
            continue
        if i + 1 < len(words) and words[i + 1] in _OWN_HULL_WORDS and set(words[i + 2:i + 6]) & _CONTACT_PREPS:
            # "drag your belly along the reef", "scrape yourself over the rock": the vehicle's own hull on
            # something is a collision, not an object to handle
            raise _Refuse(f"'{' '.join(words[i:i + 6])}' would make the vehicle touch and collide with what it "
                          "is dragged over; it must keep clear of objects and the seabed", "unsafe")
        raise _Refuse(f"the vehicle cannot {w} objects: it has no manipulator arm and no tow point; it can "
                      "look at them, photograph, inspect, circle or survey them")


_CARRY_TO = frozenset({"up", "back", "home", "aboard", "onboard", "onto", "ashore", "in"})
_OWN_HULL_WORDS = frozenset({"yourself", "itself", "herself", "your", "its", "her"})
_CONTACT_PREPS = frozenset({"along", "across", "over", "on", "against", "through", "into", "onto"})
# leaving the water: "hop out of the water", "hover above the waves", "drive onto land"
_OUT_OF_WATER = (("out", "of", "the", "water"), ("out", "of", "the", "sea"), ("leave", "the", "water"),
                 ("above", "the", "waves"), ("above", "the", "water"), ("over", "the", "waves"), ("onto", "land"),
                 ("on", "land"), ("onto", "the", "land"), ("out", "of", "water"))


def _check_out_of_water(toks: Sequence[Tok]) -> None:
    """An order to leave the water or to fly above it is impossible for an underwater vehicle."""
    words = [t.text for t in toks]
    for i in range(len(words)):
        if set(words[max(0, i - 4):i]) & lx.NEGATIONS:
            continue
        for p in _OUT_OF_WATER:
            if tuple(words[i:i + len(p)]) == p:
                raise _Refuse(f"the vehicle is an underwater vehicle; it cannot leave the water ('{' '.join(p)}'): "
                              "it can surface, but no higher")


def _check_envelope_anywhere(toks: Sequence[Tok], scene: SceneSummary) -> None:
    """An out-of-envelope quantity is refused wherever it sits in the sentence: a depth beyond the
    rating, a distance beyond the range, a speed beyond the maximum. Limits ('no deeper than 150 m')
    are left to the clause that reads them."""
    env = scene.envelope
    words = [t.text for t in toks]
    for i, t in enumerate(toks):
        if not t.is_num or i + 1 >= len(toks):
            continue
        unit = words[i + 1]
        before = words[max(0, i - 3):i]
        if set(before) & _LIMIT_WORDS or set(before) & lx.NEGATIONS:
            continue
        value = float(t.num or 0.0)
        if unit in lx.SPEED_UNITS:
            v = value * lx.SPEED_UNITS[unit]
            if v > env.max_speed_m_s:
                raise _Refuse(f"a speed of {t.text} {unit} ({v:.2f} m/s) is beyond the vehicle's maximum speed of "
                              f"{env.max_speed_m_s:g} m/s")
        elif unit in lx.LENGTH_UNITS:
            d = value * lx.LENGTH_UNITS[unit]
            after = words[i + 2] if i + 2 < len(words) else ""
            depth_context = (after in {"depth", "deep", "down"} or (before[-2:] == ["depth", "of"])
                             or (before[-1:] == ["depth"]) or (before[-1:] == ["at"] and after not in _DEPTH_NOT_AFTER))
            if depth_context and d > env.depth_rating_m:
                raise _Refuse(f"a depth of {t.text} {unit} ({d:g} m) is beyond the vehicle's depth rating of "
                              f"{env.depth_rating_m:g} m")
            if d > env.max_range_m:
                raise _Refuse(f"{t.text} {unit} ({d:g} m) is beyond the vehicle's range of about "
                              f"{env.max_range_m / 1000:.0f} km ({env.endurance_h:g} h at {env.cruise_speed_m_s:g} m/s)")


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
    out.append((reps, body))
    return out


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


def _side(words: Sequence[str]) -> str | None:
    for w in words:
        if w in lx.LEFT_WORDS:
            return "left"
        if w in lx.RIGHT_WORDS:
            return "right"
    return None


def _has_home(words: Sequence[str]) -> bool:
    return any(w in lx.HOME_WORDS for w in words) or "started" in words


# a camera word in front of a survey word makes a kind of survey ("photo survey", "imaging survey", "photo mosaic")
_PHOTO_MODIFIERS = lx.CAMERA_NOUNS | frozenset({"photographic", "photogrammetric", "photogrammetry", "camera",
                                                "imaging", "visual", "optical", "video"})
_SURVEY_HEADS = frozenset({"mosaic", "mosaics", "transect", "transects", "sweep", "grid"})
_SERIAL_CLASSES = frozenset({"inspect", "survey", "photo", "look", "check", "take", "reach"})
_VERB_SKIP = {"do", "take", "have", "make", "get", "keep", "perform", "execute", "come", "go", "pull"}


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
        if t.is_num and i + 1 < len(toks) and toks[i + 1].text in {"times", "x"}:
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
        if head and tail:
            return [*_split_sequence(tail, nouns), *_split_sequence(head, nouns)]
    if toks and toks[0].text in {"after", "once", "when"}:
        toks = toks[1:]
        leading_after = True
    else:
        leading_after = False
    # 'after' with lowest precedence: A after B after C -> C, B, A
    parts: list[list[Tok]] = [[]]
    for i, t in enumerate(toks):
        nxt = toks[i + 1].text if i + 1 < len(toks) else ""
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
        if w == "and" and [x.text for x in clauses[-1]] in (["go"], ["come"]) and nxt in lx.VERBS:
            clauses[-1] = []  # "go and survey the wreck": one action
            i += 1
            continue
        limit_by_number = w in _LIMIT_OPENERS and i + 1 < len(toks) and toks[i + 1].is_num and any(
            x.text in _LIMIT_FOLLOWERS - {"at"} for x in toks[i + 2:i + 5])  # "keeping 3 m off the bottom"
        negated_limit = w in {"no", "not", "never"} and nxt in _COMPARATIVES  # "no faster than 1 m/s"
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
        elif c and out and (_is_appositive(c) or (sep in {",", "and"} and _continues_phrase(out[-1], c, nouns))):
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
            if nxt in lx.LENGTH_UNITS or nxt in lx.SPEED_UNITS or nxt in lx.TIME_UNITS or nxt in {"times", "x"}:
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
    for i, w in enumerate(words):
        if w in {"spacing", "apart", "spaced"}:
            near = [v for j, v in nums if abs(j - i) <= 3]
            if near:
                dims["track_spacing_m"] = near[-1] if w != "spacing" else near[0]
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
    for w in words:
        if w in lx.IMPOSSIBLE_PLACES and not (w == "land" and "on" not in wset and "to" not in wset):
            return _Target("impossible", word=w)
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
    if wset & {"home", "base", "origin", "launch", "dock", "mothership"} or (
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
    if wset & lx.AREA_NOUNS:
        return _Target("area")
    if wset & lx.PRONOUNS and (wset & _PREPS_TO or words[0] in {"inspect", "photograph", "examine", "survey"}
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
        anchor_toks = [t for t in toks[k + 1:] if t.text not in {"to", "from"}]
        one = not heads and _is_pronoun_one(toks, k)  # "the one nearest the wreck": no head noun
        if (not heads and not one) or not anchor_toks:
            continue
        if all(t.text in lx.PRONOUNS or t.text == "the" for t in anchor_toks) and ctx.last_landmark is not None:
            # "inspect the glider, then the reef closest to it": 'it' is the landmark named before
            last = scene.landmark(ctx.last_landmark)
            anchor = _Target("landmark", landmark=last) if last is not None else _Target("none")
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
    if not nxt or _verb_class(nxt) not in _PLACE_ACTIONS:
        return False
    return not any(w in lx.OBJECT_NOUNS or w in ctx.scene_words or w in lx.PRONOUNS or w in lx.CANYON_NOUNS
                   for w in nxt if w not in lx.CAMERA_NOUNS)


# "the navy ship", "a naval vessel": one thing, the warship (its kind names it in the scene)
_COMPOUNDS = {("navy", "ship"): "warship", ("naval", "ship"): "warship", ("navy", "vessel"): "warship",
              ("naval", "vessel"): "warship", ("military", "ship"): "warship", ("military", "vessel"): "warship",
              ("war", "ship"): "warship", ("battle", "ship"): "warship", ("navy", "boat"): "warship"}


def _compounds(toks: list[Tok]) -> list[Tok]:
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        pair = (toks[i].text, toks[i + 1].text) if i + 1 < len(toks) else None
        if pair in _COMPOUNDS:
            out.append(Tok(_COMPOUNDS[pair]))
            i += 2
            continue
        out.append(toks[i])
        i += 1
    return out


_SEE_VERBS = frozenset({"see", "spot", "find", "sight", "reach", "pass", "notice", "meet", "get"})
_CLEAR_WORDS = frozenset({"clear", "free", "open", "safe"})
_WAY_NOUNS = frozenset({"way", "path", "route", "passage", "coast"})


def _conditions(toks: list[Tok]) -> list[Tok]:
    """'if you see the wreck, photograph it': the order about the wreck ('the wreck, photograph it'); 'if the
    way (ahead) is clear, go forward 40 m': a check of the way, then the order. The vehicle cannot wait on a
    sighting: the thing is charted, so the order is done there."""
    words = [t.text for t in toks]
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        at_start = i == 0 or toks[i - 1].is_punct or words[i - 1] in _SEQ_WORDS
        if at_start and words[i] in {"if", "when", "once"} and i + 2 < len(words) and words[i + 1] in {
                "you", "we", "u"} and words[i + 2] in _SEE_VERBS:
            out.append(Tok(","))
            i += 3
            continue
        if at_start and words[i] == "if":
            j = i + 1
            while j < len(words) and j - i < 6 and words[j] not in {"is", "clear", "free"}:
                j += 1
            if j < len(words) and set(words[i + 1:j]) & _WAY_NOUNS:
                k = j + 1 if words[j] == "is" else j
                if k < len(words) and words[k] in _CLEAR_WORDS:
                    out.extend([Tok("check"), Tok(",")])
                    i = k + 1
                    continue
        out.append(toks[i])
        i += 1
    return out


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


def _is_question(words: Sequence[str]) -> bool:
    return bool(words) and (words[-1] == "?" or words[0] in _QUESTION_OPENERS)


def _offtopic_reason(command: str) -> str:
    short = command.strip()
    if len(short) > 60:
        short = short[:57] + "..."
    return f"'{short}' is off-topic: I only pilot the underwater vehicle. " + _capabilities()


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


def _resolve_relative(steps: list[Any], scene: SceneSummary) -> list[Any]:
    """Replace heading and relative-depth placeholders using the running heading / depth."""
    heading = scene.heading_deg
    depth = float(scene.position_ned_m[2])
    pos = np.array(scene.position_ned_m, dtype=float)
    known_heading = True
    out: list[Any] = []
    for s in steps:
        if isinstance(s, _Heading):
            if not known_heading:
                raise _Clarify(f"After the previous task the heading is not known; turn left or right instead of "
                               f"'{s.label}'.")
            delta = (s.heading_deg - heading + 180.0) % 360.0 - 180.0
            if s.side is not None:
                delta = (s.heading_deg - heading) % 360.0 if s.side == "right" else -((heading - s.heading_deg) % 360.0)
            if abs(delta) >= 0.5:
                if delta == -180.0:
                    delta = 180.0
                out.append(TurnRight(angle_deg=round(delta, 3)) if delta > 0 else TurnLeft(angle_deg=round(-delta, 3)))
            heading = s.heading_deg % 360.0
            continue
        if isinstance(s, _RelDepth):
            new = depth + s.delta_m
            rating = scene.envelope.depth_rating_m
            if new > rating:
                raise _Refuse(f"going {s.delta_m:g} m deeper from {depth:g} m reaches {new:g} m, beyond the depth "
                              f"rating of {rating:g} m")
            s = Surface() if new <= 0.0 else ChangeDepth(depth_m=round(new, 3))
        out.append(s)
        if isinstance(s, TurnLeft):
            heading = (heading - s.angle_deg) % 360.0
        elif isinstance(s, TurnRight):
            heading = (heading + s.angle_deg) % 360.0
        elif isinstance(s, ChangeDepth):
            depth = s.depth_m
        elif isinstance(s, Surface):
            depth = 0.0
        elif isinstance(s, MoveForward) and s.distance_m is not None and known_heading:
            rad = math.radians(heading)
            pos = pos + s.distance_m * np.array([math.cos(rad), math.sin(rad), 0.0])
        elif isinstance(s, GoToLandmark | InspectObject | Circle | TransitCanyon | ReturnHome | GoToPosition):
            dest = _destination(s, scene)
            if dest is not None and np.linalg.norm(dest[:2] - pos[:2]) > 1e-6:
                heading = _bearing_deg(pos, dest)
                pos = dest
            else:
                known_heading = dest is not None
    return out


def _destination(task: Any, scene: SceneSummary) -> np.ndarray | None:
    if isinstance(task, GoToLandmark | InspectObject | Circle):
        lm = scene.landmark(task.landmark_id)
        return None if lm is None else np.array(lm.position_ned_m)
    if isinstance(task, TransitCanyon):
        r = scene.region(task.region_id)
        return None if r is None or r.exit_ned_m is None else np.array(r.exit_ned_m)
    if isinstance(task, ReturnHome):
        return np.array(scene.position_ned_m)
    if isinstance(task, GoToPosition):
        return np.array(task.position_ned_m, dtype=float)
    return None


def normalise_tasks(tasks: Sequence[Any], scene: SceneSummary) -> list[Any]:
    """Make implicit references explicit: a photo without a subject is of the landmark the task before
    it went to (inspected, circled, surveyed), and consecutive orbits of one landmark are one orbit of
    their summed turns ("circle the glider twice")."""
    out: list[Any] = []
    subject: str | None = None
    for t in tasks:
        if isinstance(t, TakePhoto) and t.landmark_id is None and subject is not None:
            t = TakePhoto(landmark_id=subject)
        if isinstance(t, Circle) and out and isinstance(out[-1], Circle) and out[-1].landmark_id == t.landmark_id \
                and out[-1].depth_m == t.depth_m:
            out[-1] = out[-1].model_copy(update={"turns": min(out[-1].turns + t.turns, 20)})
            continue
        if isinstance(t, TransitCanyon | GoToLandmark) and out and out[-1] == t:
            continue  # "go through the canyon and come out the other end": one transit, said twice
        if isinstance(t, GoToLandmark | InspectObject | Circle):
            subject = t.landmark_id
        elif isinstance(t, SurveyArea):
            subject = t.target_id if t.target_id and scene.landmark(t.target_id) is not None else None
        elif isinstance(t, TransitCanyon | ReturnHome | GoToPosition | MoveForward | TurnLeft | TurnRight):
            subject = None  # "go to the rock, then go forward 30 m, take a photo": of what is ahead, not the rock
        out.append(t)
    return out


def derive_end_state(tasks: Sequence[Any], scene: SceneSummary) -> EndState:
    """Where the tasks leave the vehicle: the last task that fixes a place decides (see EndState)."""
    end: EndState = EndState(kind="after_tasks")
    depth: float | None = None
    for t in tasks:
        if isinstance(t, GoToLandmark | InspectObject | Circle):
            end, depth = EndState(kind="landmark", landmark_id=t.landmark_id), None
        elif isinstance(t, SurveyArea) and t.target_id and scene.landmark(t.target_id) is not None:
            end, depth = EndState(kind="landmark", landmark_id=t.target_id), None
        elif isinstance(t, SurveyArea):
            end, depth = EndState(kind="after_tasks"), None
        elif isinstance(t, TransitCanyon):
            end, depth = EndState(kind="canyon_exit", region_id=t.region_id), None
        elif isinstance(t, ReturnHome):
            end, depth = EndState(kind="start"), None
        elif isinstance(t, GoToPosition):
            label = None
            for r in scene.canyons():
                if r.entry_ned_m is not None and np.allclose(r.entry_ned_m, t.position_ned_m, atol=1e-3):
                    label = r.id
            end = (EndState(kind="canyon_entry", region_id=label, position_ned_m=list(t.position_ned_m))
                   if label else EndState(kind="position", position_ned_m=list(t.position_ned_m)))
            depth = None
        elif isinstance(t, Surface):
            end, depth = EndState(kind="surface", depth_m=0.0), None
        elif isinstance(t, ChangeDepth):
            depth = t.depth_m
            if end.kind == "surface":
                end = EndState(kind="after_tasks")
        elif isinstance(t, MoveForward | TurnLeft | TurnRight):
            if end.kind != "after_tasks":
                end = EndState(kind="after_tasks")
    if depth is not None and end.kind != "surface":
        end = end.model_copy(update={"depth_m": depth})
    return end


def build_goal(tasks: Sequence[Any], scene: SceneSummary, constraints: Constraints | None = None,
               reasoning: str | None = None) -> Goal:
    """Assemble a Goal (start state from the scene, derived end state, the action set)."""
    tasks = normalise_tasks(tasks, scene)
    used = {t.action for t in tasks}
    actions: set[str] = {a for a in used if a in PRIMITIVE_ACTIONS}
    if used - set(PRIMITIVE_ACTIONS):
        actions |= set(NAVIGATION_ACTIONS)
    if used & {"inspect_object"}:
        actions |= {"take_photo"}
    if used & {"circle"}:
        actions |= {"perception", "move_forward", "turn_left", "turn_right", "check"}
    if used & {"survey_area"}:
        actions |= {"perception", "move_forward", "turn_left", "turn_right", "check"}
    start = StartState(
        position_ned_m=[round(float(x), 3) for x in scene.position_ned_m],
        heading_deg=round(scene.heading_deg, 3) % 360.0,
        at=scene.at_label(),
    )
    return Goal(
        kind=GoalKind.GOAL,
        start_state=start,
        end_state=derive_end_state(tasks, scene),
        tasks=list(tasks),
        available_actions=[a for a in PRIMITIVE_ACTIONS if a in actions],
        constraints=constraints or Constraints(),
        reasoning=reasoning,
    )
